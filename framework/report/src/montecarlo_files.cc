#include <smc/report/montecarlo_files.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/hash.h>
#include <smc/core/metric_unit.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <smc/compose/montecarlo_run.h>
#include <smc/output/atomic_write.h>
#include <smc/output/gnuplot.h>
#include <smc/output/output_dir.h>
#include <smc/report/montecarlo_report.h>
#include <smc/report/samples_csv.h>

namespace smc::report {

using namespace smc::compose;
using study::SampleRecord;
using namespace smc::output;

namespace {

// The plan as run.json keeps it: what a resumed run must agree with.
nlohmann::json plan_json(const MonteCarloJob& job) {
  nlohmann::json keys = nlohmann::json::array();
  for (const UncertainKey& k : job.setup.parameters) {
    keys.push_back({{"key", k.key},
                    {"distribution", to_string(k.distribution.kind)},
                    {"min", k.distribution.min},
                    {"max", k.distribution.max},
                    {"mean", k.distribution.mean},
                    {"std", k.distribution.std}});
  }
  // FNV-1a of the configuration's text: the same file with the same --set.
  ByteHash text;
  text.add(job.config->toml_text());
  const std::uint64_t hash = text.value();
  nlohmann::json correlation = nlohmann::json::array();
  for (Eigen::Index i = 0; i < job.setup.plan.correlation.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < job.setup.plan.correlation.cols(); ++j) {
      row.push_back(job.setup.plan.correlation(i, j));
    }
    correlation.push_back(row);
  }
  return {{"samples", job.setup.plan.samples},
          {"seed", job.setup.plan.seed},
          {"sampling", job.setup.plan.latin_hypercube ? "latin_hypercube" : "random"},
          {"correlation", correlation},
          {"parameters", keys},
          {"metrics", job.setup.metrics},
          {"requirements", job.requirements},
          {"configuration_hash", hash}};
}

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

// histograms.png: a panel per metric in `shown`, each drawn from its own data file in `dir`.
void mc_histograms(FigureSet& out, const fs::path& dir, const MonteCarloJob& job,
                   const std::vector<SampleRecord>& records,
                   const study::MonteCarloStatistics& report,
                   const std::vector<std::size_t>& shown) {
  const std::string title = job.title.empty() ? job.config_source : job.title;
  const PlantInfo& plant = job.flights->job().plant.info;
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
}

// scatter.png: the ranking metric `q` against the key that drives it, `q->driver`.
void mc_scatter(FigureSet& out, const fs::path& dir, const MonteCarloJob& job,
                const std::vector<SampleRecord>& records, const study::MonteCarloStatistics& report,
                std::vector<study::MonteCarloStatistics::Quantiles>::const_iterator q) {
  const std::string title = job.title.empty() ? job.config_source : job.title;
  const PlantInfo& plant = job.flights->job().plant.info;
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
          gnuplot_string(key_label(q->driver, *job.flights->job().plant.plant)) + "\nset ylabel " +
          gnuplot_string(metric_label(job.setup.rank_by, plant)) + "\n" +
          gnuplot_canvas_title(
              {"smc montecarlo: " + title,
               "the key that drives it: Spearman " + format_number(c.rho, 2) + " [" +
                   format_number(c.interval.lower, 2) + ", " + format_number(c.interval.upper, 2) +
                   "], p = " + format_number(c.p_value, 2) + ", n = " + std::to_string(c.n)},
              800, 9) +
          "plot '.scatter.csv' using 1:2 with points pt 7 ps 0.4 lc rgb '#1f77b4'\n");
}

// Checks a run to --resume in `dir` and reads its samples, cutting a line torn by the
// interruption.
std::vector<SampleRecord> mc_resume(const MonteCarloJob& job, const fs::path& dir,
                                    const fs::path& csv, const fs::path& plan) {
  if (!fs::is_regular_file(plan) || !fs::is_regular_file(csv)) {
    throw Error("--resume: '" + dir.string() +
                "' holds no interrupted run (run.json and samples.csv); run without --resume");
  }
  std::ifstream in(plan);
  nlohmann::json given;
  try {
    given = nlohmann::json::parse(in);
  } catch (const std::exception&) {
    throw Error("--resume: '" + plan.string() + "' is not JSON; start a new run");
  }
  if (given != plan_json(job)) {
    throw Error("--resume: '" + dir.string() +
                "' holds another run (its run.json differs: configuration, seed, samples, "
                "keys or metrics); resume with the same configuration and options, or start "
                "a new run in another folder");
  }
  std::vector<SampleRecord> records = read_samples(job, csv);
  // Cut a line torn by the interruption: the samples are appended after the last whole one.
  std::uintmax_t whole = samples_header(job).size();
  for (const SampleRecord& r : records) whole += sample_line(r).size();
  std::error_code ec;
  fs::resize_file(csv, whole, ec);
  if (ec) throw Error("--resume: cannot cut '" + csv.string() + "': " + ec.message());
  return records;
}

// A new run's folder: emptied, with run.json and the header of samples.csv.
void mc_start(const MonteCarloJob& job, const fs::path& dir, bool force, const fs::path& csv,
              const fs::path& plan) {
  check_output_dir(dir, force);  // Never the working folder or one that holds it.
  std::error_code ec;
  if (fs::exists(dir, ec)) fs::remove_all(dir, ec);
  if (!ec) fs::create_directories(dir, ec);
  if (ec) {
    throw Error("cannot create the output folder '" + dir.string() + "': " + ec.message() +
                "; choose a folder you may write");
  }
  atomic_write(plan, plan_json(job).dump(2) + "\n");
  atomic_write(csv, samples_header(job));
}

// interrupted.txt, where a user finds it when the interruption took the console too (mpirun
// stops forwarding output when it ends a job after losing a rank).
void mc_interrupted(const fs::path& dir, std::size_t n, std::size_t total) {
  atomic_write(dir / "interrupted.txt",
               "smc montecarlo was interrupted (SIGINT, or SIGTERM: under mpirun, a lost rank) "
               "after " +
                   std::to_string(n) + " of " + std::to_string(total) + " samples.\n" +
                   (n == 0 ? std::string("samples.csv holds none yet")
                           : "samples.csv keeps samples 0 to " + std::to_string(n - 1)) +
                   "; samples " + std::to_string(n) + " to " + std::to_string(total - 1) +
                   " are missing.\nContinue with the same command and --resume, on any "
                   "number of ranks.\n");
}

}  // namespace

FigureSet montecarlo_figure_scripts(const fs::path& dir, const MonteCarloJob& job,
                                    const std::vector<SampleRecord>& records,
                                    const study::MonteCarloStatistics& report) {
  FigureSet out;
  // A panel per metric with a value somewhere (reaching_time may have none).
  std::vector<std::size_t> shown;
  for (std::size_t m = 0; m < report.quantiles.size() && shown.size() < kMaxPanels; ++m) {
    if (report.quantiles[m].defined > 0) shown.push_back(m);
  }
  if (shown.empty()) {
    out.notes.push_back("no metric has a value in any sample: no histograms were drawn");
    return out;
  }
  mc_histograms(out, dir, job, records, report, shown);
  // The key that drives the ranking metric, against it: only a significant one (a scatter of
  // a null relation would show noise as a finding).
  const auto q = std::find_if(report.quantiles.begin(), report.quantiles.end(),
                              [&](const auto& x) { return x.metric == job.setup.rank_by; });
  if (q != report.quantiles.end() && q->driver_test) {
    mc_scatter(out, dir, job, records, report, q);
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
                                                  const study::MonteCarloStatistics& report) {
  const FigureSet figures = montecarlo_figure_scripts(dir, job, records, report);
  std::vector<std::string> notes = draw_figures(dir, figures.scripts);
  for (const std::string& f : figures.data) fs::remove(dir / f);
  notes.insert(notes.end(), figures.notes.begin(), figures.notes.end());
  return notes;
}

std::vector<SampleRecord> run_montecarlo(
    const MonteCarloJob& job, const fs::path& dir, bool force, bool resume,
    std::vector<std::string>& notes, const std::function<void(std::size_t, std::size_t)>& progress,
    const std::atomic<bool>* stop, const Runner* runner) {
  const fs::path csv = dir / "samples.csv", plan = dir / "run.json";
  std::vector<SampleRecord> records;
  if (resume) {
    records = mc_resume(job, dir, csv, plan);
  } else {
    mc_start(job, dir, force, csv, plan);
  }
  std::error_code ignored;
  fs::remove(dir / "interrupted.txt", ignored);
  // Whole lines only, a batch at a time: an interrupted run leaves a file to resume.
  std::ofstream out(csv, std::ios::binary | std::ios::app);
  if (!out) throw Error("cannot append to '" + csv.string() + "'");
  const std::size_t total = job.spec.sampler->size();
  const auto append = [&](const std::vector<SampleRecord>& done, std::size_t first) {
    std::string lines;
    for (std::size_t i = first; i < done.size(); ++i) lines += sample_line(done[i]);
    out << lines;
    out.flush();
    if (!out) throw Error("cannot append to '" + csv.string() + "' (disk full?)");
    if (progress) progress(done.size(), total);
  };
  if (!study::run_samples(job.spec, records, append, stop, runner)) {
    mc_interrupted(dir, records.size(), total);
    return records;
  }
  const study::MonteCarloStatistics report = study::montecarlo_statistics(job.spec, records);
  atomic_write(dir / "report.md", montecarlo_markdown(job, records, report));
  atomic_write(dir / "montecarlo.json", montecarlo_json(job, records, report).dump(2) + "\n");
  for (std::string& n : write_montecarlo_figures(dir, job, records, report)) {
    notes.push_back(std::move(n));
  }
  return records;
}

}  // namespace smc::report
