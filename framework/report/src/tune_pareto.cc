#include <smc/report/tune_pareto.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/metric_unit.h>
#include <cmath>
#include <limits>

#include <smc/output/atomic_write.h>
#include <smc/output/gnuplot.h>

namespace smc::report {

using namespace smc::compose;
using namespace smc::output;

namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "NaN";
  std::string out;
  append_round_trip(out, v);
  return out;
}

}  // namespace

std::size_t pareto_constraint(const TuneJob& job) {
  const std::vector<MetricBound>& bounds = job.setup.spec.constraints;
  for (std::size_t j = 0; j < bounds.size(); ++j) {
    if (bounds[j].at_most && bounds[j].path.rfind("max_abs_error.", 0) == 0) return j;
  }
  throw ConfigError(job.config_source +
                    ": --pareto sweeps a bound on a tracking error, and the tuning has none: add "
                    "\"max_abs_error.<output> <= <ft>\" to [requirements] bounds or [tune] "
                    "constraints");
}

double worst_value(const study::PointScore& p, std::size_t bound) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const study::ScenarioScore& s : p.scenarios) {
    if (bound >= s.values.size() || !s.values[bound]) return std::nan("");
    worst = std::max(worst, *s.values[bound]);
  }
  return worst;
}

ParetoSweep pareto_sweep(const TuneJob& job, const study::TuneResult& tuned, int k,
                         const std::atomic<bool>* stop) {
  if (k < 2) throw ConfigError("--pareto " + std::to_string(k) + ": give 2 or more points");
  ParetoSweep sweep;
  sweep.constraint = pareto_constraint(job);
  const double b = job.setup.spec.constraints[sweep.constraint].value;
  sweep.metric = job.setup.spec.constraints[sweep.constraint].path;
  study::TuneSpec spec = job.setup.spec;
  spec.sensitivity = false;
  spec.validation = 0;  // Each point of the front is a search; the tuned point is validated.
  spec.cliffs = false;
  // Bounds rise, so a point feasible for one is feasible for the next: each tuning starts from
  // the best feasible point so far (the tuned point once the bound reaches its own), and the
  // front never gets worse as the bound loosens.
  sweep.points.reserve(static_cast<std::size_t>(k));  // `best` points into it.
  const study::PointScore* best = nullptr;
  std::vector<double> start = tuned.best.values;
  for (int i = 0; i < k; ++i) {
    if (stop != nullptr && stop->load()) {
      sweep.complete = false;
      break;
    }
    const double bound = b * (0.5 + static_cast<double>(i) / static_cast<double>(k - 1));
    if (bound >= b && tuned.best.feasible &&
        (best == nullptr || tuned.best.objective < best->objective)) {
      best = &tuned.best;
    }
    if (best != nullptr) start = best->values;
    spec.constraints[sweep.constraint].value = bound;
    for (std::size_t v = 0; v < spec.variables.size(); ++v) spec.variables[v].start = start[v];
    const study::TuneResult r = study::tune(spec, *job.scenarios, {}, stop);
    ParetoPoint p{bound, r.best, worst_value(r.best, sweep.constraint), r.evaluations};
    sweep.complete = sweep.complete && r.complete;
    if (best == nullptr) start = r.best.values;
    sweep.points.push_back(std::move(p));
    if (sweep.points.back().best.feasible &&
        (best == nullptr || sweep.points.back().best.objective <= best->objective)) {
      best = &sweep.points.back().best;
    }
  }
  return sweep;
}

std::string write_pareto_data(const std::filesystem::path& dir, const TuneJob& job,
                              const study::TuneResult& tuned, const ParetoSweep& sweep) {
  std::string csv = "bound,achieved,objective,feasible,evaluations";
  for (const study::TuneVariable& v : job.setup.spec.variables) csv += "," + v.key;
  csv += "\n";
  for (const ParetoPoint& p : sweep.points) {
    csv += number(p.bound) + "," + number(p.achieved) + "," + number(p.best.objective) + "," +
           (p.best.feasible ? "1" : "0") + "," + std::to_string(p.evaluations);
    for (double v : p.best.values) csv += "," + number(v);
    csv += "\n";
  }
  atomic_write(dir / "pareto.csv", csv);
  const auto marked = [&](const study::PointScore& p) {
    return number(worst_value(p, sweep.constraint)) + "," + number(p.objective) + "\n";
  };
  // The configured start point and the tuned point, as inline data.
  std::string g =
      "set terminal pngcairo noenhanced size 800,520 font 'Sans,9'\n"
      "set output 'pareto.png'\nset datafile separator ','\n"
      "set datafile columnheaders\nset key tmargin right horizontal\nset grid\n";
  const PlantInfo& plant = job.scenarios->job(0).plant.info;
  g += "set xlabel " +
       gnuplot_string("worst " + metric_label(sweep.metric, plant) + " over the scenarios") + "\n";
  g += "set ylabel " + gnuplot_string("objective (chatter)") + "\n";
  // Over the plot (whose left margin shifts its centre) and the legend: 700 of the 800 px.
  g += "set title " +
       gnuplot_title({"smc tune --pareto: " + (job.title.empty() ? job.config_source : job.title)},
                     title_width(700, 9)) +
       "\n";
  // A header line each: columnheaders applies to datablocks too.
  g += "$start << EOD\nx,y\n" + marked(tuned.start) + "EOD\n$tuned << EOD\nx,y\n" +
       marked(tuned.best) + "EOD\n";
  g += "plot 'pareto.csv' using 2:($4 == 1 ? $3 : NaN) with linespoints pt 7 lc rgb '#1f77b4' "
       "title 'front (feasible)', '' using 2:($4 == 0 ? $3 : NaN) with points pt 6 lc rgb "
       "'#aaaaaa' title 'no feasible point', $start using 1:2 with points pt 5 ps 1.6 lc rgb "
       "'#ff7f0e' title " +
       gnuplot_string(tuned.start.feasible ? "configured (start)"
                                           : "configured (start), infeasible") +
       ", $tuned using 1:2 with points pt 9 ps 1.8 lc rgb '#d62728' title 'tuned'\n";
  return g;
}

}  // namespace smc::report
