// tune_pareto.cc: `smc tune --pareto K` (tune_pareto.h) on tune_example2.toml cut down to a
// tiny budget and short flights: the swept bound is the tracking error's, its K values are
// evenly spaced over [0.5 b, 1.5 b], each point's achieved error is its worst scenario's, and
// pareto.csv holds every point with the script reading it.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/compose/tune_run.h>
#include <smc/report/tune_pareto.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/expect.h"

namespace smc {
namespace {
namespace report_tune_pareto_test {

namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const std::string kExample =
    (fs::path(SMC_PROJECT_DIR) / "plants/aircraft_longitudinal/examples/tune_example2.toml")
        .string();

compose::TuneJob job_of(std::vector<std::string> overrides = {}) {
  for (const char* o :
       {"simulation.t_final=0.05", "tune.noise_realizations=1", "tune.validation_realizations=0",
        "tune.global_evaluations=3", "tune.local=\"none\"", "tune.sensitivity=false"}) {
    overrides.push_back(o);
  }
  PluginSearchPath path;
  path.folders = {SMC_REAL_PLUGIN_DIR};
  return compose::prepare_tune(compose::load_config(kExample, overrides), path, std::nullopt, 1);
}

struct Tuned {
  compose::TuneJob job;
  study::TuneResult result;
};

const Tuned& tuned() {
  static const Tuned t = [] {
    compose::TuneJob job = job_of();
    study::TuneResult result = compose::run_tune(job);
    return Tuned{std::move(job), std::move(result)};
  }();
  return t;
}

TEST(ReportTunePareto, TheSweptBoundIsTheTrackingErrors) {
  const compose::TuneJob& job = tuned().job;
  const std::size_t j = report::pareto_constraint(job);
  ASSERT_LT(j, job.setup.spec.constraints.size());
  EXPECT_EQ(job.setup.spec.constraints[j].path, "max_abs_error.h");
  EXPECT_EQ(job.setup.spec.constraints[j].value, 50.0);  // [requirements] of the example.
  // The first such bound, wherever it stands.
  const compose::TuneJob reordered = job_of(
      {"requirements.bounds=[\"state_deviation.u.max_abs <= 10\", \"max_abs_error.h <= 40\"]"});
  EXPECT_EQ(report::pareto_constraint(reordered), 1u);
}

TEST(ReportTunePareto, WithoutATrackingErrorBoundThereIsNothingToSweep) {
  const compose::TuneJob job =
      job_of({"requirements.bounds=[\"state_deviation.u.max_abs <= 10\"]"});
  EXPECT_THROW((void)report::pareto_constraint(job), ConfigError);
  const std::string message = test::message_of([&] { (void)report::pareto_constraint(job); });
  EXPECT_TRUE(contains(message, "max_abs_error.")) << message;
  EXPECT_THROW((void)report::pareto_sweep(job, tuned().result, 3), ConfigError);
  // A lower bound (>=) on the error is not one to sweep either.
  const compose::TuneJob at_least = job_of({"requirements.bounds=[\"max_abs_error.h >= 1\"]"});
  EXPECT_THROW((void)report::pareto_constraint(at_least), ConfigError);
}

TEST(ReportTunePareto, FewerThanTwoPointsAreRefused) {
  for (const int k : {1, 0, -3}) {
    EXPECT_THROW((void)report::pareto_sweep(tuned().job, tuned().result, k), ConfigError) << k;
  }
}

TEST(ReportTunePareto, TheWorstValueIsTheLargestOverTheScenarios) {
  study::PointScore p;
  p.scenarios.resize(3);
  p.scenarios[0].values = {4.0, 1.0};
  p.scenarios[1].values = {9.5, 2.0};
  p.scenarios[2].values = {-1.0, 3.0};
  EXPECT_EQ(report::worst_value(p, 0), 9.5);
  EXPECT_EQ(report::worst_value(p, 1), 3.0);
  // Undefined on one scenario, or no such bound: NaN.
  p.scenarios[1].values[1] = std::nullopt;
  EXPECT_TRUE(std::isnan(report::worst_value(p, 1)));
  EXPECT_TRUE(std::isnan(report::worst_value(p, 2)));
}

TEST(ReportTunePareto, TheSweepTunesAtEvenlySpacedBounds) {
  const Tuned& t = tuned();
  const report::ParetoSweep sweep = report::pareto_sweep(t.job, t.result, 3);
  EXPECT_TRUE(sweep.complete);
  EXPECT_EQ(sweep.metric, "max_abs_error.h");
  EXPECT_EQ(sweep.constraint, report::pareto_constraint(t.job));
  ASSERT_EQ(sweep.points.size(), 3u);
  const std::vector<double> bounds = {25.0, 50.0, 75.0};  // 0.5 b, b, 1.5 b with b = 50.
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    const report::ParetoPoint& p = sweep.points[i];
    EXPECT_NEAR(p.bound, bounds[i], 1e-12) << i;
    EXPECT_GT(p.evaluations, 0) << i;  // Each bound is a tuning of its own.
    // What it achieved is its worst scenario's value of the swept metric.
    const double worst = report::worst_value(p.best, sweep.constraint);
    if (std::isnan(worst)) {
      EXPECT_TRUE(std::isnan(p.achieved)) << i;
    } else {
      EXPECT_EQ(p.achieved, worst) << i;
    }
    ASSERT_EQ(p.best.values.size(), t.job.setup.spec.variables.size());
    for (std::size_t v = 0; v < p.best.values.size(); ++v) {
      EXPECT_GE(p.best.values[v], t.job.setup.spec.variables[v].lower);
      EXPECT_LE(p.best.values[v], t.job.setup.spec.variables[v].upper);
    }
  }
}

TEST(ReportTunePareto, AStoppedSweepIsIncomplete) {
  const std::atomic<bool> stop{true};
  const report::ParetoSweep sweep = report::pareto_sweep(tuned().job, tuned().result, 4, &stop);
  EXPECT_FALSE(sweep.complete);
  EXPECT_TRUE(sweep.points.empty());
}

TEST(ReportTunePareto, TheDataFileHoldsEveryPointAndTheScriptReadsIt) {
  const Tuned& t = tuned();
  const report::ParetoSweep sweep = report::pareto_sweep(t.job, t.result, 2);
  const fs::path dir =
      fs::temp_directory_path() / ("smc_tune_pareto_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string script = report::write_pareto_data(dir, t.job, t.result, sweep);
  ASSERT_TRUE(fs::is_regular_file(dir / "pareto.csv"));
  std::ifstream in(dir / "pareto.csv");
  std::string header;
  std::getline(in, header);
  std::string expected = "bound,achieved,objective,feasible,evaluations";
  for (const study::TuneVariable& v : t.job.setup.spec.variables) expected += "," + v.key;
  EXPECT_EQ(header, expected);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), sweep.points.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    // The first field reads back to the point's bound.
    EXPECT_EQ(std::stod(rows[i].substr(0, rows[i].find(','))), sweep.points[i].bound) << rows[i];
    EXPECT_EQ(std::count(rows[i].begin(), rows[i].end(), ','),
              std::count(header.begin(), header.end(), ','));
  }
  // The script writes pareto.png and reads the file written beside it.
  EXPECT_TRUE(contains(script, "set output 'pareto.png'")) << script;
  EXPECT_TRUE(contains(script, "pareto.csv")) << script;
  fs::remove_all(dir);
}

}  // namespace report_tune_pareto_test
}  // namespace
}  // namespace smc
