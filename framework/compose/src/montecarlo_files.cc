#include <smc/base/format.h>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <smc/compose/atomic_write.h>
#include <smc/compose/gnuplot.h>
#include <smc/compose/montecarlo_run.h>

namespace smc::compose {

namespace {

namespace fs = std::filesystem;

constexpr std::size_t kBins = 30;
constexpr std::size_t kMaxPanels = 12;

std::string num(double v) {
  std::string out;
  append_round_trip(out, v);
  return out;
}

// The histogram of metric m over the completed samples: "center,count,width" rows.
std::string histogram(const std::vector<SampleRecord>& records, std::size_t m) {
  std::vector<double> v;
  for (const SampleRecord& s : records) {
    if (s.outcome == "completed" && s.metrics[m] && std::isfinite(*s.metrics[m])) {
      v.push_back(*s.metrics[m]);
    }
  }
  std::string csv = "center,count,width\n";
  if (v.empty()) return csv;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const double low = *lo, width = *hi > low ? (*hi - low) / kBins : 1.0;
  std::vector<std::size_t> count(kBins, 0);
  for (double x : v) {
    ++count[std::min(kBins - 1, static_cast<std::size_t>((x - low) / width))];
  }
  for (std::size_t b = 0; b < kBins; ++b) {
    csv += num(low + (static_cast<double>(b) + 0.5) * width) + "," + std::to_string(count[b]) +
           "," + num(width) + "\n";
  }
  return csv;
}

}  // namespace

std::vector<std::string> write_montecarlo_figures(const fs::path& dir, const MonteCarloJob& job,
                                                  const std::vector<SampleRecord>& records,
                                                  const MonteCarloReport& report) {
  const std::string title = job.title.empty() ? job.config_source : job.title;
  // A panel per metric with a value somewhere (reaching_time may have none).
  std::vector<std::size_t> shown;
  for (std::size_t m = 0; m < report.quantiles.size() && shown.size() < kMaxPanels; ++m) {
    if (report.quantiles[m].defined > 0) shown.push_back(m);
  }
  if (shown.empty()) return {"no metric has a value in any sample: no histograms were drawn"};
  const std::size_t panels = shown.size();
  const std::size_t cols = panels > 4 ? 3 : 1;
  const std::size_t rows = (panels + cols - 1) / cols;
  std::string h = "set terminal pngcairo noenhanced size " + std::to_string(420 * cols + 80) + "," +
                  std::to_string(std::max<std::size_t>(260 * rows, 360)) +
                  " font 'Sans,8'\nset output 'histograms.png'\nset datafile separator ','\n"
                  "set datafile columnheaders\nset key off\nset grid\nset style fill solid 0.6\n"
                  "set multiplot layout " +
                  std::to_string(rows) + "," + std::to_string(cols) + " title " +
                  gnuplot_string("smc montecarlo: " + title + ", " +
                                 std::to_string(report.samples) + " samples") +
                  "\n";
  std::vector<std::string> data;
  for (const std::size_t m : shown) {
    const std::string file = ".hist" + std::to_string(m) + ".csv";
    atomic_write(dir / file, histogram(records, m));
    data.push_back(file);
    h += "set title " +
         gnuplot_string("n = " + std::to_string(report.quantiles[m].defined) + " of " +
                        std::to_string(report.samples)) +
         "\nset xlabel " + gnuplot_string(job.setup.metrics[m], 80) +
         "\nset ylabel 'samples'\nplot " + gnuplot_string(file) +
         " using 1:2:3 with boxes lc rgb '#1f77b4'\n";
  }
  h += "unset multiplot\nset output\n";
  std::vector<std::pair<std::string, std::string>> figures{{"histograms.png", h}};
  // The key that drives the ranking metric, against it: only a significant one (a scatter of
  // a null relation would show noise as a finding).
  const auto q = std::find_if(report.quantiles.begin(), report.quantiles.end(),
                              [&](const auto& x) { return x.metric == job.setup.rank_by; });
  std::vector<std::string> skipped;
  if (q != report.quantiles.end() && q->driver_test) {
    std::size_t j = 0;
    while (job.setup.parameters[j].key != q->driver) ++j;
    const std::size_t m = static_cast<std::size_t>(q - report.quantiles.begin());
    std::string csv = "x,y\n";
    for (const SampleRecord& s : records) {
      if (s.outcome == "completed" && s.metrics[m] && std::isfinite(*s.metrics[m])) {
        csv += num(s.values[j]) + "," + num(*s.metrics[m]) + "\n";
      }
    }
    atomic_write(dir / ".scatter.csv", csv);
    data.push_back(".scatter.csv");
    const study::RankCorrelation& c = *q->driver_test;
    figures.emplace_back(
        "scatter.png",
        "set terminal pngcairo noenhanced size 800,560 font 'Sans,9'\nset output "
        "'scatter.png'\nset datafile separator ','\nset datafile columnheaders\nset key off\n"
        "set grid\nset xlabel " +
            gnuplot_string(q->driver) + "\nset ylabel " + gnuplot_string(job.setup.rank_by) +
            "\nset title " + gnuplot_string("smc montecarlo: " + title) + " . \"\\n\" . " +
            gnuplot_string(
                "the key that drives it: Spearman " + format_number(c.rho, 2) + " [" +
                format_number(c.interval.lower, 2) + ", " + format_number(c.interval.upper, 2) +
                "], p = " + format_number(c.p_value, 2) + ", n = " + std::to_string(c.n)) +
            "\nplot '.scatter.csv' using 1:2 with points pt 7 ps 0.4 lc rgb '#1f77b4'\n");
  } else if (q != report.quantiles.end()) {
    skipped.push_back("scatter.png was not drawn: " +
                      std::string(q->tested ? "no key is significantly correlated with "
                                            : "the correlation of every key is undefined for ") +
                      job.setup.rank_by + " (5%, Bonferroni over the keys)");
  }
  std::vector<std::string> notes = draw_figures(dir, figures);
  for (const std::string& f : data) fs::remove(dir / f);
  notes.insert(notes.end(), skipped.begin(), skipped.end());
  return notes;
}

}  // namespace smc::compose
