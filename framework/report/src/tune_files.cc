#include <smc/report/tune_files.h>

#include <smc/compose/tune_run.h>
#include <smc/report/tune_report.h>
#include <smc/report/tuned_toml.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/study/optimize.h>
#include <smc/study/tune.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <smc/output/atomic_write.h>
#include <smc/output/gnuplot.h>
#include <smc/output/output_dir.h>
#include <smc/report/run_files.h>
#include <smc/report/tune_pareto.h>

namespace smc::report {

using namespace smc::compose;
using namespace smc::output;

namespace {

// convergence.csv and the script of convergence.png: every evaluation's objective, feasible
// ones apart from infeasible ones, and the best feasible objective so far as a step line.
// Penalized points (a scenario that failed) are left off the scale.
std::string convergence(const std::filesystem::path& stage, const TuneJob& job,
                        const study::TuneResult& r) {
  std::string csv = "evaluation,objective,feasible,best_feasible\n";
  double best = std::numeric_limits<double>::infinity();
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const study::HistoryEntry& e : r.optimizer.history) {
    const double f = e.value.objective;
    if (e.feasible) best = std::min(best, f);
    csv += std::to_string(e.evaluation) + ",";
    append_round_trip(csv, f);
    csv += e.feasible ? ",1," : ",0,";
    if (std::isfinite(best)) {
      append_round_trip(csv, best);
    } else {
      csv += "NaN";
    }
    csv += "\n";
    if (f < 0.1 * study::kFailedObjective) {  // Failed points are off the scale.
      low = std::min(low, f);
      high = std::max(high, f);
    }
  }
  atomic_write(stage / "convergence.csv", csv);
  std::string g =
      "set terminal pngcairo noenhanced size 800,480 font 'Sans,9'\n"
      "set output 'convergence.png'\nset datafile separator ','\n"
      "set datafile columnheaders\nset key tmargin right horizontal\nset grid\n"
      "set xlabel 'evaluation'\nset ylabel 'objective'\n";
  if (std::isfinite(low)) {
    const bool log = low > 0.0 && high / low > 100.0;
    if (log) g += "set logscale y\n";
    const double pad = log ? 1.0 : 0.05 * std::max(high - low, 1e-12);
    g += "set yrange [" + format_number(log ? low / 1.5 : low - pad, 6) + ":" +
         format_number(log ? high * 1.5 : high + pad, 6) + "]\n";
  }
  // Where the local polish starts, dashed.
  for (const study::HistoryEntry& e : r.optimizer.history) {
    if (e.stage == study::Stage::kLocal) {
      g += "set arrow from " + std::to_string(e.evaluation) + ", graph 0 to " +
           std::to_string(e.evaluation) + ", graph 1 nohead dt 2 lc rgb '#555555'\n" +
           "set label " + gnuplot_string("local polish") + " at " + std::to_string(e.evaluation) +
           ", graph 0.95 offset 0.5, 0\n";
      break;
    }
  }
  // Over the plot (whose left margin shifts its centre) and the legend: 700 of the 800 px.
  g += "set title " +
       gnuplot_title({"smc tune: " + (job.title.empty() ? job.config_source : job.title)},
                     title_width(700, 9)) +
       "\nplot 'convergence.csv' using 1:($3 == 1 ? $2 : NaN) with points pt 7 ps 0.6 "
       "lc rgb '#1f77b4' title 'feasible', "
       "'' using 1:($3 == 0 ? $2 : NaN) with points pt 1 ps 0.6 lc rgb '#aaaaaa' title "
       "'infeasible', '' using 1:4 with steps lw 2 lc rgb '#d62728' title 'best feasible'\n";
  return g;
}

}  // namespace

std::vector<std::string> write_tuning(const std::filesystem::path& dir, bool force,
                                      const TuneJob& job, const study::TuneResult& r,
                                      const TuneExtras& extras) {
  const ParetoSweep* pareto = extras.pareto;
  check_output_dir(dir, force);
  std::vector<std::string> notes;
  write_staged(dir, [&](const std::filesystem::path& stage) {
    atomic_write(stage / "tuned.toml", tuned_toml(job, r));
    atomic_write(stage / "tuning.json", tuning_json(job, r, extras).dump(2) + "\n");
    atomic_write(stage / "report.md", tuning_report(job, r, extras));
    std::vector<std::pair<std::string, std::string>> figures{
        {"convergence.png", convergence(stage, job, r)}};
    if (pareto != nullptr) {
      figures.emplace_back("pareto.png", write_pareto_data(stage, job, r, *pareto));
    }
    for (std::string& note : draw_figures(stage, figures)) notes.push_back(std::move(note));
    // The tuned controller on every scenario, flown as `smc simulate` flies tuned.toml.
    for (std::size_t k = 0; k < job.scenarios->size(); ++k) {
      const std::filesystem::path folder = stage / "scenarios" / job.scenarios->name(k);
      std::filesystem::create_directories(folder);
      std::string note;
      try {
        SimulationJob flown = job.scenarios->job_at(k, r.best.values);
        flown.title = (job.title.empty() ? job.config_source : job.title) + ", tuned, scenario " +
                      job.scenarios->name(k);
        (void)write_run(folder, flown, run_simulation(flown), note);
      } catch (const Error& e) {
        note = std::string("the tuned point could not be flown: ") + e.what();
      }
      if (!note.empty()) notes.push_back(job.scenarios->name(k) + ": " + note);
    }
  });
  return notes;
}

}  // namespace smc::report
