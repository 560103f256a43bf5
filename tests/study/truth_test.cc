// The nominal model and the truth, kept apart: the design, the trim and the linearization use
// [plant.params]; the simulator flies [plant.params] then [plant.truth]. A study that names a
// plant parameter perturbs the truth only, so every sample and cell flies the nominal design
// (one design fingerprint), unless it says redesign = true.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/metric_paths.h>
#include <algorithm>
#include <fstream>
#include <iterator>
#include <set>

#include <smc/compose/compare_run.h>
#include <smc/compose/design_fingerprint.h>
#include <smc/compose/montecarlo_run.h>
#include <smc/compose/simulate_config.h>
#include <smc/compose/tune_run.h>
#include <smc/compose/tune_scenarios.h>
#include <smc/report/compare_files.h>
#include <smc/report/compare_report.h>
#include <smc/report/montecarlo_files.h>
#include <smc/report/montecarlo_report.h>
#include <smc/report/samples_csv.h>
#include <smc/report/tune_files.h>
#include <smc/report/tune_report.h>
#include <smc/report/tuned_toml.h>

#include "support/real_plugins.h"

namespace smc {
namespace {
namespace truth_test {

using ::testing::HasSubstr;

// The maglev held at 8 mm by a trim: its linear model is the exact Jacobian at the trim, so it
// depends on the mass, and gravity makes a wrong mass an unmatched offset the design must ride.
const std::string kMaglev = R"(
[plant]
plugin = "maglev"
[plant.trim]
gap = 0.008
[surface]
designer = "lqr"
Q = [[1e5, 0.0], [0.0, 1.0]]
[reaching]
law = "exponential"
k = [1.0]
q = [20.0]
[smoothing]
kind = "saturation"
delta = 0.05
[simulation]
t_final = 0.3
dt = 2e-4
control_period = 0.002
initial_state = { gap = 0.009 }
[settling]
rate_band = 1.0
)";

compose::Config config_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  compose::Config c = compose::Config::from_string(text, "truth.toml", ".");
  for (const std::string& s : sets) c.apply_override(s);
  return c;
}

compose::SimulationJob prepare(const std::string& text, const std::vector<std::string>& sets = {}) {
  return compose::prepare_simulation(config_of(text, sets), test::real_plugins());
}

double nominal_mass(const compose::SimulationJob& job) {
  return std::get<double>(job.plant.plant->parameter_values().at("mass"));
}

// The flight of `job`'s own controller on a truth configured here, straight from the loaded
// library: the loop a reviewer writes to re-fly a study's row.
SimulationResult fly_on_truth(const compose::SimulationJob& job, const std::string& name,
                              double value) {
  ParameterSet params = job.plant.plant->parameter_values();
  params.set(name, value);
  const std::shared_ptr<Plant> truth = job.plant.make_configured(params);
  const std::unique_ptr<Controller> controller = job.make_controller();
  SimulationOptions options = job.options;
  options.log_trajectory = false;
  return simulate(*truth, *controller, job.references, options, job.metrics);
}

std::vector<std::optional<double>> all_metrics(const Metrics& m) {
  std::vector<std::optional<double>> out;
  visit_metrics(
      m, [&](const std::vector<std::string>&, std::optional<double> v) { out.push_back(v); });
  return out;
}

TEST(Truth, TheDesignIsTheNominalsAndTheFlightIsTheTruths) {
  const compose::SimulationJob nominal = prepare(kMaglev);
  const double m0 = nominal_mass(nominal);
  const std::string heavier = "plant.truth.mass=" + format_number(1.2 * m0, 17);
  const compose::SimulationJob truth = prepare(kMaglev, {heavier});
  // The same gains, bit for bit, about the same trim: the design never saw the truth.
  ASSERT_TRUE(truth.design && nominal.design);
  EXPECT_EQ(truth.design->design.surface.G, nominal.design->design.surface.G);
  EXPECT_EQ(truth.design->design.L, nominal.design->design.L);
  EXPECT_EQ(truth.operating.point.u, nominal.operating.point.u);
  EXPECT_EQ(compose::design_fingerprint(truth), compose::design_fingerprint(nominal));
  // The flight is the truth's: what the controller does on a plant configured here.
  const SimulationResult flown = compose::run_simulation(truth);
  const SimulationResult alone = fly_on_truth(nominal, "mass", 1.2 * m0);
  EXPECT_EQ(all_metrics(flown.metrics), all_metrics(alone.metrics));
  const double offset_truth = flown.metrics.states.at(0).final;
  const double offset_nominal = compose::run_simulation(nominal).metrics.states.at(0).final;
  EXPECT_GT(std::abs(offset_truth - offset_nominal), 1e-7) << "the heavier ball flew alike";
  // Setting the nominal's mass instead trims and designs again: another design.
  const compose::SimulationJob redesigned =
      prepare(kMaglev, {"plant.params.mass=" + format_number(1.2 * m0, 17)});
  EXPECT_NE(compose::design_fingerprint(redesigned), compose::design_fingerprint(nominal));
  EXPECT_NE(redesigned.operating.point.u, nominal.operating.point.u);
}

std::string monte_carlo(const std::string& extra) {
  return kMaglev + R"(
[montecarlo]
samples = 8
seed = 3
metrics = ["state_deviation.gap.final", "state_deviation.gap.max_abs_final"]
)" + extra +
         R"(
[[montecarlo.parameters]]
key = "plant.params.mass"
distribution = "uniform"
min = 0.016
max = 0.024
)";
}

TEST(Truth, AMonteCarloOfATrimmedPlantFliesOneDesignOnEverySample) {
  const compose::MonteCarloJob job = compose::prepare_montecarlo(
      config_of(monte_carlo("")), test::real_plugins(), std::nullopt, 1);
  ASSERT_EQ(job.setup.parameters.size(), 1u);
  EXPECT_EQ(job.setup.parameters[0].key, "plant.truth.mass");
  EXPECT_EQ(job.setup.design, compose::StudyDesign::kNominal);
  EXPECT_THAT(report::samples_header(job), HasSubstr("plant.truth.mass,design,design_fingerprint"));
  std::vector<study::SampleRecord> records;
  ASSERT_TRUE(study::run_samples(job.spec, records));
  const compose::SimulationJob& base = job.flights->job();
  const std::string print = compose::design_fingerprint(base);
  std::vector<double> finals, loop_finals;
  for (const study::SampleRecord& s : records) {
    EXPECT_EQ(s.design, print) << "sample " << s.index << " flew another design";
    EXPECT_THAT(report::sample_line(s), HasSubstr(",nominal," + print + ","));
    // The independent loop: the base design flown on the sample's truth.
    const SimulationResult r = fly_on_truth(base, "mass", s.values[0]);
    ASSERT_TRUE(s.metrics[0].has_value());
    EXPECT_EQ(metric_value(r.metrics, "state_deviation.gap.final"), s.metrics[0]) << s.index;
    EXPECT_EQ(metric_value(r.metrics, "state_deviation.gap.max_abs_final"), s.metrics[1]);
    finals.push_back(*s.metrics[0]);
    loop_finals.push_back(*metric_value(r.metrics, "state_deviation.gap.final"));
  }
  // The spread is the truth's, and it is there: the design did not follow the samples.
  const auto spread = [](const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
  };
  EXPECT_EQ(spread(finals), spread(loop_finals));
  EXPECT_GT(spread(finals), 1e-7);

  // The same row as one `smc simulate` with its truth key set, to the last bit.
  const study::SampleRecord& s = records.at(3);
  std::string v;
  append_round_trip(v, s.values[0]);
  const compose::SimulationJob alone = prepare(monte_carlo(""), {"plant.truth.mass=" + v});
  const SimulationResult r = compose::run_simulation(alone);
  EXPECT_EQ(metric_value(r.metrics, "state_deviation.gap.final"), s.metrics[0]);
  EXPECT_EQ(compose::design_fingerprint(alone), print);
}

TEST(Truth, AMonteCarloThatRedesignsSaysSoAndFliesADesignPerSample) {
  const compose::MonteCarloJob job = compose::prepare_montecarlo(
      config_of(monte_carlo("redesign = true\n")), test::real_plugins(), std::nullopt, 1);
  EXPECT_EQ(job.setup.parameters[0].key, "plant.params.mass");
  std::vector<study::SampleRecord> records;
  ASSERT_TRUE(study::run_samples(job.spec, records));
  std::set<std::string> prints;
  for (const study::SampleRecord& s : records) {
    prints.insert(s.design);
    EXPECT_THAT(report::sample_line(s), HasSubstr(",redesigned,"));
  }
  EXPECT_EQ(prints.size(), records.size()) << "a redesigning study flew a shared design";
  EXPECT_EQ(prints.count(compose::design_fingerprint(job.flights->job())), 0u);
}

void expect_refused(const std::string& text, const std::vector<std::string>& sets,
                    const std::vector<std::string>& words) {
  try {
    (void)prepare(text, sets);
    ADD_FAILURE() << "accepted " << (sets.empty() ? text : sets.front());
  } catch (const ConfigError& e) {
    for (const std::string& w : words) EXPECT_THAT(e.what(), HasSubstr(w));
  }
}

TEST(Truth, ABadTruthIsRefusedAtItsKey) {
  expect_refused(kMaglev, {"plant.truth.mas=0.02"},
                 {"--set plant.truth.mas=0.02", "did you mean 'mass'"});
  expect_refused(kMaglev, {"plant.truth.mass=-1"}, {"plant.truth.mass", "mass"});
  expect_refused(kMaglev, {"plant.truth=3"}, {"plant.truth", "[plant.truth]"});
  // A truth of other sizes than the nominal model could not be flown by its controller.
  const std::string linear = R"(
[plant]
plugin = "linear"
[plant.params]
A = [[0.0, 1.0], [0.0, 0.0]]
B = [[0.0], [1.0]]
[plant.truth]
A = [[0.0]]
B = [[1.0]]
[surface]
designer = "pole_placement"
poles = [-2.0]
)";
  expect_refused(linear, {}, {"plant.truth", "other states or inputs"});
}

TEST(Truth, AnElementOfATruthMatrixStartsFromTheNominalOne) {
  const std::string linear = R"(
[plant]
plugin = "linear"
[plant.params]
A = [[0.0, 1.0], [-2.0, -0.5]]
B = [[0.0], [1.0]]
[surface]
designer = "pole_placement"
poles = [-2.0]
[reaching]
lambda = [-1.0]
rho = 0.5
[smoothing]
delta = 0.1
)";
  const compose::SimulationJob job = prepare(linear, {"plant.truth.A[1][0]=-3"});
  const Eigen::MatrixXd A = std::get<Eigen::MatrixXd>(job.truth.plant->parameter_values().at("A"));
  EXPECT_EQ(A(0, 0), 0.0);
  EXPECT_EQ(A(0, 1), 1.0);
  EXPECT_EQ(A(1, 0), -3.0);
  EXPECT_EQ(A(1, 1), -0.5);
  EXPECT_EQ(job.design->design.model.A(1, 0), -2.0);  // The design's model is the nominal.
}

TEST(Truth, AStudyWhoseDesignReadsTheTruthCannotStayNominal) {
  const std::string file =
      std::string(SMC_PROJECT_DIR) + "/plants/aircraft_longitudinal/examples/example3_dB.toml";
  const std::string plan = R"(
[[montecarlo.parameters]]
key = "plant.params.dB_LO"
distribution = "uniform"
min = -0.3
max = 0.0
)";
  std::string text;
  {
    std::ifstream in(file);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  try {
    (void)compose::prepare_montecarlo(config_of(text + "[montecarlo]\n" + plan),
                                      test::real_plugins(), 2);
    ADD_FAILURE() << "a from_truth design was kept nominal over a varied truth";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("from_truth"));
    EXPECT_THAT(e.what(), HasSubstr("redesign = true"));
  }
  EXPECT_NO_THROW((void)compose::prepare_montecarlo(
      config_of(text + "[montecarlo]\nredesign = true\n" + plan), test::real_plugins(), 2));
}

TEST(Truth, ACompareScenarioPerturbsTheTruthOfEveryVariant) {
  const auto grid = [](const std::string& redesign) {
    return kMaglev + "[compare]\n" + redesign + R"(
[[compare.reaching]]
name = "slow"
set = { "reaching.q" = [10.0] }
[[compare.reaching]]
name = "fast"
set = { "reaching.q" = [30.0] }
[[compare.scenario]]
name = "nominal"
[[compare.scenario]]
name = "heavy"
set = { "plant.params.mass" = 0.024 }
)";
  };
  const compose::CompareJob job =
      compose::prepare_compare(config_of(grid("")), test::real_plugins(), 1);
  EXPECT_EQ(job.setup.scenarios[1].keys.at(0), "plant.truth.mass");
  const study::CompareResult r = compose::run_compare(job);
  ASSERT_EQ(r.rows.size(), 4u);
  for (const study::CompareRow& row : r.rows) ASSERT_TRUE(row.failure.empty()) << row.failure;
  // Rows are variant-major: each variant flies one design on both scenarios.
  EXPECT_EQ(r.rows[0].design, r.rows[1].design);
  EXPECT_EQ(r.rows[2].design, r.rows[3].design);
  EXPECT_NE(r.rows[0].design, r.rows[2].design);
  const nlohmann::json j = report::compare_json(job, r);
  EXPECT_EQ(j["rows"][1]["design"], "nominal");
  EXPECT_THAT(report::compare_markdown(job, r), HasSubstr("designed once on the nominal model"));

  const compose::CompareJob again =
      compose::prepare_compare(config_of(grid("redesign = true\n")), test::real_plugins(), 1);
  EXPECT_EQ(again.setup.scenarios[1].keys.at(0), "plant.params.mass");
  const study::CompareResult r2 = compose::run_compare(again);
  EXPECT_NE(r2.rows[0].design, r2.rows[1].design);
  EXPECT_EQ(report::compare_json(again, r2)["rows"][1]["design"], "redesigned");
}

TEST(Truth, ATuningScenarioPerturbsTheTruthUnderTheTunedDesign) {
  const auto tune = [](const std::string& redesign) {
    return kMaglev + "[tune]\n" + redesign + R"(
global_evaluations = 4
local_evaluations = 2
[[tune.variables]]
key = "reaching.q[0]"
min = 5.0
max = 40.0
[[tune.scenarios]]
name = "nominal"
[[tune.scenarios]]
name = "heavy"
set = { "plant.params.mass" = 0.08 }
)";
  };
  const compose::TuneJob job =
      compose::prepare_tune(config_of(tune("")), test::real_plugins(), 1, 1);
  ASSERT_EQ(job.setup.scenarios.size(), 2u);
  EXPECT_TRUE(job.setup.scenarios[1].set.contains("plant.truth.mass"));
  EXPECT_FALSE(job.setup.scenarios[1].set.contains("plant.params.mass"));
  EXPECT_EQ(job.setup.scenarios[1].design, compose::StudyDesign::kNominal);
  // At any point, both scenarios fly the same gains; the heavy one on a heavier truth.
  for (double q : {7.0, 25.0}) {
    const study::Flight a = job.scenarios->fly(0, {q});
    const study::Flight b = job.scenarios->fly(1, {q});
    ASSERT_TRUE(a.failure.empty() && b.failure.empty()) << a.failure << b.failure;
    EXPECT_EQ(a.design, b.design) << q;
    EXPECT_NE(a.result.metrics.states.at(0).final, b.result.metrics.states.at(0).final);
  }
  // A scenario that redesigns flies gains of its own, and says so.
  std::string text = tune("");
  text.insert(text.find("set = { \"plant.params.mass\""), "redesign = true\n");
  const compose::TuneJob redesigned =
      compose::prepare_tune(config_of(text), test::real_plugins(), 1, 1);
  EXPECT_TRUE(redesigned.setup.scenarios[1].set.contains("plant.params.mass"));
  EXPECT_EQ(redesigned.setup.scenarios[1].design, compose::StudyDesign::kRedesigned);
  EXPECT_NE(redesigned.scenarios->fly(0, {7.0}).design, redesigned.scenarios->fly(1, {7.0}).design);
}

TEST(Truth, AScenarioThatSetsAParameterBothWaysIsRefused) {
  const std::string both = R"(set = { "plant.params.mass" = 0.08, "plant.truth.mass" = 0.07 })";
  try {
    (void)compose::prepare_tune(config_of(kMaglev + R"(
[tune]
[[tune.variables]]
key = "reaching.q[0]"
min = 5.0
max = 40.0
[[tune.scenarios]]
name = "heavy"
)" + both + "\n"),
                                test::real_plugins(), 1, 1);
    ADD_FAILURE() << "a tune scenario set the mass twice";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("plant.truth.mass twice"));
  }
  try {
    (void)compose::prepare_compare(config_of(kMaglev + R"(
[[compare.reaching]]
name = "slow"
[[compare.scenario]]
name = "heavy"
)" + both + "\n"),
                                   test::real_plugins(), 1);
    ADD_FAILURE() << "a compare scenario set the mass twice";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("plant.truth.mass twice"));
  }
}

}  // namespace truth_test
}  // namespace
}  // namespace smc
