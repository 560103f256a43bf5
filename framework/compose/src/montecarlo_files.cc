#include <smc/base/format.h>
#include <smc/core/metric_unit.h>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <smc/compose/atomic_write.h>
#include <smc/compose/gnuplot.h>
#include <smc/compose/montecarlo_run.h>

namespace smc::compose {

namespace {

// A sampled key with the unit of the plant parameter it sets ("plant.truth.K [N m/rad]"); the
// key alone for any other key, or a parameter without a unit.
std::string key_label(const std::string& key, const Plant& plant) {
  for (const char* prefix : {"plant.truth.", "plant.params."}) {
    const std::string p = prefix;
    if (key.compare(0, p.size(), p) != 0) continue;
    const std::string name = key.substr(p.size(), key.find('[') - p.size());
    for (const ParameterSpec& spec : plant.parameters()) {
      if (spec.name == name && !spec.unit.empty() && spec.unit != "-") {
        return key + " [" + spec.unit + "]";
      }
    }
  }
  return key;
}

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

FigureSet montecarlo_figure_scripts(const fs::path& dir, const MonteCarloJob& job,
                                    const std::vector<SampleRecord>& records,
                                    const MonteCarloReport& report) {
  FigureSet out;
  const std::string title = job.title.empty() ? job.config_source : job.title;
  const PlantInfo& plant = job.flights->job().plant.info;
  // A panel per metric with a value somewhere (reaching_time may have none).
  std::vector<std::size_t> shown;
  for (std::size_t m = 0; m < report.quantiles.size() && shown.size() < kMaxPanels; ++m) {
    if (report.quantiles[m].defined > 0) shown.push_back(m);
  }
  if (shown.empty()) {
    out.notes.push_back("no metric has a value in any sample: no histograms were drawn");
    return out;
  }
  const std::size_t panels = shown.size();
  const std::size_t cols = panels > 4 ? 3 : 1;
  const std::size_t rows = (panels + cols - 1) / cols;
  const std::size_t width = 420 * cols + 80;
  std::string h = "set terminal pngcairo noenhanced size " + std::to_string(width) + "," +
                  std::to_string(std::max<std::size_t>(260 * rows, 360)) +
                  " font 'Sans,8'\nset output 'histograms.png'\nset datafile separator ','\n"
                  "set datafile columnheaders\nset key off\nset grid\nset style fill solid 0.6\n"
                  "set multiplot layout " +
                  std::to_string(rows) + "," + std::to_string(cols) + " title " +
                  gnuplot_title({"smc montecarlo: " + title,
                                 std::to_string(report.samples) + " samples, a panel per metric"},
                                title_width(width, 8)) +
                  "\n";
  for (const std::size_t m : shown) {
    const std::string file = ".hist" + std::to_string(m) + ".csv";
    atomic_write(dir / file, histogram(records, m));
    out.data.push_back(file);
    h += "set title " +
         gnuplot_string("n = " + std::to_string(report.quantiles[m].defined) + " of " +
                        std::to_string(report.samples)) +
         "\nset xlabel " + gnuplot_string(metric_label(job.setup.metrics[m], plant), 80) +
         "\nset ylabel 'samples'\nplot " + gnuplot_string(file) +
         " using 1:2:3 with boxes lc rgb '#1f77b4'\n";
  }
  h += "unset multiplot\nset output\n";
  out.scripts.emplace_back("histograms.png", h);
  // The key that drives the ranking metric, against it: only a significant one (a scatter of
  // a null relation would show noise as a finding).
  const auto q = std::find_if(report.quantiles.begin(), report.quantiles.end(),
                              [&](const auto& x) { return x.metric == job.setup.rank_by; });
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
    out.data.push_back(".scatter.csv");
    const study::RankCorrelation& c = *q->driver_test;
    out.scripts.emplace_back(
        "scatter.png",
        "set terminal pngcairo noenhanced size 800,560 font 'Sans,9'\nset output "
        "'scatter.png'\nset datafile separator ','\nset datafile columnheaders\nset key off\n"
        "set grid\nset xlabel " +
            gnuplot_string(key_label(q->driver, *job.flights->job().plant.plant)) +
            "\nset ylabel " + gnuplot_string(metric_label(job.setup.rank_by, plant)) + "\n" +
            gnuplot_canvas_title({"smc montecarlo: " + title,
                                  "the key that drives it: Spearman " + format_number(c.rho, 2) +
                                      " [" + format_number(c.interval.lower, 2) + ", " +
                                      format_number(c.interval.upper, 2) + "], p = " +
                                      format_number(c.p_value, 2) + ", n = " + std::to_string(c.n)},
                                 800, 9) +
            "plot '.scatter.csv' using 1:2 with points pt 7 ps 0.4 lc rgb '#1f77b4'\n");
  } else if (q != report.quantiles.end()) {
    out.notes.push_back("scatter.png was not drawn: " +
                        std::string(q->tested ? "no key is significantly correlated with "
                                              : "the correlation of every key is undefined for ") +
                        job.setup.rank_by + " (5%, Bonferroni over the keys)");
  }
  return out;
}

std::vector<std::string> write_montecarlo_figures(const fs::path& dir, const MonteCarloJob& job,
                                                  const std::vector<SampleRecord>& records,
                                                  const MonteCarloReport& report) {
  const FigureSet figures = montecarlo_figure_scripts(dir, job, records, report);
  std::vector<std::string> notes = draw_figures(dir, figures.scripts);
  for (const std::string& f : figures.data) fs::remove(dir / f);
  notes.insert(notes.end(), figures.notes.begin(), figures.notes.end());
  return notes;
}

}  // namespace smc::compose
