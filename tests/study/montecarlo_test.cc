// Monte Carlo: fractions and quantiles right on a plant whose answer is known in closed form,
// the same bits for any thread count and after an interrupt and a resume, a sample that flies
// as `smc simulate` with its keys set, and bad distributions refused by name. The report
// separates findings from noise: no driver (and no scatter) for a key that does not matter,
// the key that does named, undefined correlations null and "–", one row per verdict.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <algorithm>
#include <sstream>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/metric_paths.h>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include <smc/compose/montecarlo_run.h>
#include <smc/compose/simulate_config.h>
#include <smc/output/gnuplot.h>
#include <smc/output/json_values.h>
#include <smc/report/montecarlo_files.h>
#include <smc/report/montecarlo_report.h>
#include <smc/report/run_report.h>
#include <smc/study/montecarlo_statistics.h>

#include <support/example2.h>
#include <support/real_plugins.h>
#include <support/run_command.h>

namespace smc {
namespace {
namespace montecarlo_test {

using ::testing::HasSubstr;

// x' = a x, x(0) = 1, no control, a ~ U[-2, 1]: x(T) = e^{aT} ≤ 1 exactly when a ≤ 0, so the
// requirement holds with probability 2/3, and x(T)'s quantile at p is e^{T (3p − 2)}.
constexpr double kT = 4.0;
std::string first_order(const std::string& extra = "") {
  return R"(
[plant]
plugin = "linear"
[plant.params]
A = [[0.0]]
B = [[1.0]]
[controller]
kind = "fixed"
L = [[0.0]]
M = [[1.0]]
N = [[0.0]]
rho = 0.0
delta = 1.0
[simulation]
t_final = 4.0
dt = 0.01
[simulation.initial_state]
x1 = 1.0
[requirements]
settled = false
bounds = ["state_deviation.x1.final <= 1"]
[montecarlo]
seed = 7
rank_by = "state_deviation.x1.final"
metrics = ["state_deviation.x1.final"]
)" + extra +
         R"(
[[montecarlo.parameters]]
key = "plant.params.A[0][0]"
distribution = "uniform"
min = -2.0
max = 1.0
)";
}

compose::Config config_of(const std::string& text) {
  return compose::Config::from_string(text, "mc.toml", ".");
}

TEST(MonteCarlo, FractionsAndQuantilesAreRightOnAPlantKnownInClosedForm) {
  const std::size_t n = 1500;
  const compose::MonteCarloJob job =
      compose::prepare_montecarlo(config_of(first_order()), test::real_plugins(), n);
  std::vector<study::SampleRecord> records;
  ASSERT_TRUE(study::run_samples(job.spec, records));
  ASSERT_EQ(records.size(), n);
  const study::MonteCarloStatistics r = study::montecarlo_statistics(job.spec, records);
  // The requirement's fraction: its interval holds 2/3, and the estimate is within 4 standard
  // errors of it.
  const auto met = std::find_if(r.fractions.begin(), r.fractions.end(), [](const auto& f) {
    return f.what == "state_deviation.x1.final <= 1";
  });
  ASSERT_NE(met, r.fractions.end());
  const double p = 2.0 / 3.0, se = std::sqrt(p * (1 - p) / n);
  EXPECT_LE(met->ci.lower, p);
  EXPECT_GE(met->ci.upper, p);
  EXPECT_NEAR(met->fraction, p, 4 * se);
  EXPECT_NEAR(met->ci.upper - met->ci.lower, 2 * 1.96 * se, 0.1 * se);
  // Every sample completes (|x| ≤ e^4) and each count is the records' own.
  EXPECT_EQ(r.fractions[0].count, n);
  // Quantiles of x(T) = e^{aT}: the estimate at p lies between the closed form at p ± 4 SE.
  const study::MonteCarloStatistics::Quantiles& q = r.quantiles.at(0);
  ASSERT_EQ(q.defined, n);
  for (std::size_t i = 1; i + 1 < study::statistics_quantiles().size(); ++i) {
    const double level = study::statistics_quantiles()[i];
    const double spread = 4 * std::sqrt(level * (1 - level) / n);
    const auto closed = [](double u) { return std::exp(kT * (3 * u - 2)); };
    EXPECT_GE(q.values[i], closed(level - spread) * (1 - 1e-6)) << level;
    EXPECT_LE(q.values[i], closed(level + spread) * (1 + 1e-6)) << level;
  }
  // x(T) increases with a: Spearman is 1 to rounding (RK4 keeps the order), and a drives it.
  // The sampled plant.params key is the truth's.
  EXPECT_EQ(q.driver, "plant.truth.A[0][0]");
  ASSERT_TRUE(q.driver_test.has_value());
  EXPECT_GT(q.driver_test->rho, 0.999999);
  EXPECT_EQ(q.driver_test->n, n);
  EXPECT_LT(q.driver_test->p_value, 1e-100);
  // The worst sample has the largest a.
  double largest = -1e9;
  for (const study::SampleRecord& s : records) largest = std::max(largest, s.values[0]);
  EXPECT_EQ(records[r.worst.front()].values[0], largest);
}

std::string read(const std::filesystem::path& file) {
  return test::read_file(file);
}

// A title is data in report.md: a line break would end its heading and a '|' split a table cell.
TEST(MonteCarlo, TheReportTitleIsOneMarkdownLine) {
  const compose::MonteCarloJob job = compose::prepare_montecarlo(
      config_of("title = \"climb\\rand\\nsecond | line\"\n" + first_order()), test::real_plugins(),
      20);
  std::vector<study::SampleRecord> records;
  ASSERT_TRUE(study::run_samples(job.spec, records));
  const std::string md =
      report::montecarlo_markdown(job, records, study::montecarlo_statistics(job.spec, records));
  EXPECT_EQ(md.substr(0, md.find('\n')), "# smc montecarlo: climb and second \\| line");
}

TEST(MonteCarlo, TheSameBitsForAnyThreadCountAndAfterAnInterruptAndAResume) {
  // Latin hypercube, and measurement noise: each sample's seed is a column of samples.csv.
  const std::string text =
      first_order("sampling = \"latin_hypercube\"\n[simulation.noise]\nstd = { x1 = 0.01 }\n");
  const compose::Config config = config_of(text);
  test::TempDir dir;
  std::vector<std::string> notes;
  // Uninterrupted on one thread.
  const compose::MonteCarloJob one =
      compose::prepare_montecarlo(config, test::real_plugins(), 500, {}, 1);
  (void)report::run_montecarlo(one, dir.path() / "one", false, false, notes);
  // Two threads, stopped after the first chunk, a torn line appended, then resumed.
  const compose::MonteCarloJob two =
      compose::prepare_montecarlo(config, test::real_plugins(), 500, {}, 2);
  std::atomic<bool> stop{false};
  const std::vector<study::SampleRecord> partial = report::run_montecarlo(
      two, dir.path() / "two", false, false, notes,
      [&](std::size_t done, std::size_t) { stop = done >= 64; }, &stop);
  ASSERT_LT(partial.size(), 500u);
  ASSERT_GE(partial.size(), 64u);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "two" / "report.md"));
  {
    std::ofstream torn(dir.path() / "two" / "samples.csv", std::ios::app);
    torn << partial.size() << ",-0.5,compl";
  }
  // The torn line is dropped and flown again.
  const std::vector<study::SampleRecord> all =
      report::run_montecarlo(two, dir.path() / "two", false, true, notes);
  ASSERT_EQ(all.size(), 500u);
  ASSERT_TRUE(all[7].noise_seed.has_value());
  EXPECT_NE(all[7].noise_seed, all[8].noise_seed);
  for (const char* file : {"samples.csv", "report.md", "montecarlo.json", "run.json"}) {
    EXPECT_TRUE(read(dir.path() / "one" / file) == read(dir.path() / "two" / file)) << file;
  }
  // Another seed is another run: resuming it in that folder is refused.
  const compose::MonteCarloJob other =
      compose::prepare_montecarlo(config, test::real_plugins(), 500, 8, 2);
  try {
    (void)report::run_montecarlo(other, dir.path() / "two", false, true, notes);
    ADD_FAILURE() << "resumed another run";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("holds another run"));
  }
}

TEST(MonteCarlo, ASampleOfTheAircraftFliesAsItsKeysSetAlone) {
  const std::string file = std::string(SMC_PROJECT_DIR) +
                           "/plants/aircraft_longitudinal/examples/montecarlo_example2.toml";
  // At a 4 ms step, cheaper under the sanitizers, with sensor noise on q (each sample's own).
  const std::vector<std::string> base = {"simulation.dt=0.004", "simulation.noise.std.q=0.002",
                                         "simulation.noise.bandwidth_hz=25"};
  const compose::Config config = compose::load_config(file, base);
  const compose::MonteCarloJob job = compose::prepare_montecarlo(config, test::real_plugins(), 6);
  EXPECT_TRUE(job.flights->direct());  // Truth-only plant parameters: the nominal design flies.
  std::vector<study::SampleRecord> records;
  ASSERT_TRUE(study::run_samples(job.spec, records));
  for (const study::SampleRecord& s : records) {
    std::vector<std::string> sets = base;
    ASSERT_TRUE(s.noise_seed.has_value());
    sets.push_back("simulation.noise.seed=" + std::to_string(*s.noise_seed));
    for (std::size_t j = 0; j < s.values.size(); ++j) {
      std::string v;
      append_round_trip(v, s.values[j]);
      sets.push_back(job.setup.parameters[j].key + "=" + v);
    }
    const compose::SimulationJob alone =
        compose::prepare_simulation(compose::load_config(file, sets), test::real_plugins());
    const SimulationResult result = compose::run_simulation(alone);
    const Verdict v = compose::judge(alone, result);
    EXPECT_EQ(v.passed(), s.passed) << s.index;
    EXPECT_EQ(v.settling.settled, s.settled) << s.index;
    EXPECT_EQ(std::string(to_string(result.outcome)), s.outcome) << s.index;
    ASSERT_EQ(v.requirements.size(), s.met.size());
    for (std::size_t j = 0; j < s.met.size(); ++j) EXPECT_EQ(v.requirements[j].met, s.met[j]);
    for (std::size_t m = 0; m < job.setup.metrics.size(); ++m) {
      EXPECT_EQ(metric_value(result.metrics, job.setup.metrics[m]), s.metrics[m])
          << s.index << " " << job.setup.metrics[m];
    }
  }
}

// x' = a x + u with u = −(x + w), w the sensor noise (std 0.2, each sample's own seed): the
// state's IAE varies from sample to sample with the noise. plant.params.input_max[0], a limit
// of the truth that |u| (about 1) never reaches, is a key the dynamics ignore; with
// `a_key`, A[0][0] is sampled too, and it matters.
std::string noisy_loop(std::uint64_t seed, bool a_key) {
  std::string text = R"(
[plant]
plugin = "linear"
[plant.params]
A = [[-0.5]]
B = [[1.0]]
input_max = [1000.0]
[controller]
kind = "fixed"
L = [[-1.0]]
M = [[1.0]]
N = [[0.0]]
rho = 0.0
delta = 1.0
[simulation]
t_final = 4.0
dt = 0.01
[simulation.initial_state]
x1 = 1.0
[simulation.noise]
std = { x1 = 0.2 }
[requirements]
settled = false
bounds = ["state_deviation.x1.iae <= 100"]
[montecarlo]
samples = 150
rank_by = "state_deviation.x1.iae"
metrics = ["state_deviation.x1.iae"]
seed = )" + std::to_string(seed) +
                     R"(
[[montecarlo.parameters]]
key = "plant.params.input_max[0]"
distribution = "uniform"
min = 50.0
max = 100.0
)";
  if (a_key) {
    text += R"(
[[montecarlo.parameters]]
key = "plant.params.A[0][0]"
distribution = "uniform"
min = -1.5
max = 0.5
)";
  }
  return text;
}

TEST(MonteCarloReport, AKeyTheDynamicsIgnoreIsNoDriver) {
  // Twenty studies of the ignored key: its p-value is uniform, so about 1 in 20 falls below
  // 0.05 by chance (5 or more of 20 has probability 0.003), and none of it is a finding. The
  // old report named the key in every study.
  int named = 0;
  double sum_p = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const compose::MonteCarloJob job =
        compose::prepare_montecarlo(config_of(noisy_loop(seed, false)), test::real_plugins());
    std::vector<study::SampleRecord> records;
    ASSERT_TRUE(study::run_samples(job.spec, records));
    const study::MonteCarloStatistics r = study::montecarlo_statistics(job.spec, records);
    const study::MonteCarloStatistics::Quantiles& q = r.quantiles.at(0);
    ASSERT_EQ(q.defined, 150u);
    ASSERT_TRUE(q.tested);
    const std::optional<study::RankCorrelation>& c = r.correlation.at(0).at(0);
    ASSERT_TRUE(c.has_value()) << "the noise makes the metric vary: " << seed;
    sum_p += c->p_value;
    // Named exactly when its p-value (one key: no correction) is below 5%.
    EXPECT_EQ(!q.driver.empty(), c->p_value < 0.05) << seed;
    if (q.driver.empty()) {
      const std::string md = report::montecarlo_markdown(job, records, r);
      EXPECT_THAT(md, HasSubstr("| no key is significant |")) << seed;
      const nlohmann::json j = report::montecarlo_json(job, records, r);
      const nlohmann::json& m = j["quantiles"]["state_deviation.x1.iae"];
      EXPECT_TRUE(m["driver"].is_null());
      EXPECT_EQ(m["driver_verdict"], "no key is significant");
      EXPECT_FALSE(
          j["spearman"]["plant.truth.input_max[0]"]["state_deviation.x1.iae"]["significant"]
              .get<bool>());
    } else {
      ++named;
    }
  }
  EXPECT_LE(named, 4);
  EXPECT_NEAR(sum_p / 20.0, 0.5, 0.2);  // Uniform: mean 1/2, its sd over 20 is 0.065.
}

// The scatter's x axis is a plant parameter: it carries the parameter's unit.
TEST(MonteCarloReport, TheScatterAxisOfAPlantParameterHasItsUnit) {
  std::ifstream file(std::string(SMC_PROJECT_DIR) +
                     "/plants/flexible_joint/examples/step_trim.toml");
  std::stringstream text;
  text << file.rdbuf() << R"(
[montecarlo]
samples = 60
seed = 3
rank_by = "tracking.q1.overshoot"
[[montecarlo.parameters]]
key = "plant.params.K"
distribution = "uniform"
min = 70.0
max = 130.0
)";
  const compose::MonteCarloJob job =
      compose::prepare_montecarlo(config_of(text.str()), test::real_plugins());
  std::vector<study::SampleRecord> records;
  ASSERT_TRUE(study::run_samples(job.spec, records));
  const study::MonteCarloStatistics report = study::montecarlo_statistics(job.spec, records);
  const auto overshoot =
      std::find_if(report.quantiles.begin(), report.quantiles.end(),
                   [](const auto& q) { return q.metric == "tracking.q1.overshoot"; });
  ASSERT_NE(overshoot, report.quantiles.end());
  ASSERT_EQ(overshoot->driver, "plant.truth.K");
  test::TempDir dir;
  const output::FigureSet f = report::montecarlo_figure_scripts(dir.path(), job, records, report);
  const auto scatter = std::find_if(f.scripts.begin(), f.scripts.end(),
                                    [](const auto& s) { return s.first == "scatter.png"; });
  ASSERT_NE(scatter, f.scripts.end());
  EXPECT_THAT(scatter->second,
              HasSubstr("set xlabel " + output::gnuplot_string("plant.truth.K [N m/rad]")));
}

TEST(MonteCarloReport, TheKeyThatMattersIsNamedAndTheScatterDrawnOnlyThen) {
  test::TempDir dir;
  std::vector<std::string> notes;
  // With A sampled beside the ignored key, A is the driver, whatever the ignored key's p-value.
  const compose::MonteCarloJob both =
      compose::prepare_montecarlo(config_of(noisy_loop(1, true)), test::real_plugins());
  const std::vector<study::SampleRecord> records =
      report::run_montecarlo(both, dir.path() / "both", false, false, notes);
  const study::MonteCarloStatistics r = study::montecarlo_statistics(both.spec, records);
  const study::MonteCarloStatistics::Quantiles& q = r.quantiles.at(0);
  EXPECT_EQ(q.driver, "plant.truth.A[0][0]");
  ASSERT_TRUE(q.driver_test.has_value());
  // The IAE of e^{(a−1)t}, 1/(1 − a) without the noise, grows with a.
  EXPECT_GT(q.driver_test->rho, 0.8);
  EXPECT_TRUE(study::bonferroni_significant(q.driver_test->p_value, 2));
  EXPECT_EQ(q.driver_test->n, 150u);
  const std::string md = read(dir.path() / "both" / "report.md");
  EXPECT_THAT(md, HasSubstr("| plant.truth.A[0][0] (0."));
  EXPECT_THAT(md, HasSubstr("p × 2 < 0.05"));
  EXPECT_THAT(md, HasSubstr("state_deviation.x1.iae (n = 150)"));
  const nlohmann::json j = nlohmann::json::parse(read(dir.path() / "both" / "montecarlo.json"));
  EXPECT_EQ(j["quantiles"]["state_deviation.x1.iae"]["driver"], "plant.truth.A[0][0]");
  EXPECT_EQ(j["significance"]["tests"], 2);
  const bool drawn = !output::find_gnuplot().empty();
  EXPECT_EQ(std::filesystem::exists(dir.path() / "both" / "scatter.png"), drawn);
  // The ignored key alone, on a seed where it is not significant: no scatter, and a note.
  std::uint64_t seed = 1;
  for (;; ++seed) {
    const compose::MonteCarloJob job =
        compose::prepare_montecarlo(config_of(noisy_loop(seed, false)), test::real_plugins());
    std::vector<study::SampleRecord> rows;
    ASSERT_TRUE(study::run_samples(job.spec, rows));
    if (study::montecarlo_statistics(job.spec, rows).quantiles.at(0).driver.empty()) break;
    ASSERT_LT(seed, 20u) << "the ignored key is significant on 20 seeds in a row";
  }
  notes.clear();
  const compose::MonteCarloJob alone =
      compose::prepare_montecarlo(config_of(noisy_loop(seed, false)), test::real_plugins());
  (void)report::run_montecarlo(alone, dir.path() / "alone", false, false, notes);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "alone" / "scatter.png"));
  EXPECT_EQ(std::filesystem::exists(dir.path() / "alone" / "histograms.png"), drawn);
  bool said = false;
  for (const std::string& n : notes) {
    said = said || n.find(
                       "scatter.png was not drawn: no key is significantly correlated with "
                       "state_deviation.x1.iae") != std::string::npos;
  }
  EXPECT_TRUE(said);
}

TEST(MonteCarloReport, AnUndefinedCorrelationIsNullAndADashNeverZero) {
  // x' = a x, a in [0.1, 1]: x grows from 1 and never reaches the surface, so reaching_time is
  // never defined; x1.final is, and a drives it.
  std::string text = first_order();
  text.replace(text.find("min = -2.0"), 10, "min = 0.1");
  text.replace(text.find("metrics = [\"state_deviation.x1.final\"]"),
               std::string("metrics = [\"state_deviation.x1.final\"]").size(),
               "metrics = [\"state_deviation.x1.final\", \"reaching_time\"]");
  // A second key that nothing the metrics see reads: the settled test's band (settled is
  // not required here).
  text +=
      "\n[[montecarlo.parameters]]\nkey = \"settling.error_band\"\ndistribution = "
      "\"uniform\"\nmin = 0.01\nmax = 0.2\n";
  const compose::MonteCarloJob job =
      compose::prepare_montecarlo(config_of(text), test::real_plugins(), 60);
  std::vector<study::SampleRecord> records;
  ASSERT_TRUE(study::run_samples(job.spec, records));
  std::size_t reached = 0;
  for (const study::SampleRecord& s : records) reached += s.metrics.at(1).has_value() ? 1 : 0;
  ASSERT_EQ(reached, 0u) << "the test needs a metric no sample defines";
  const study::MonteCarloStatistics r = study::montecarlo_statistics(job.spec, records);
  const study::MonteCarloStatistics::Quantiles& never = r.quantiles.at(1);
  EXPECT_EQ(never.defined, 0u);
  EXPECT_FALSE(never.tested);
  EXPECT_TRUE(never.driver.empty());
  for (std::size_t key = 0; key < 2; ++key) EXPECT_FALSE(r.correlation[key][1].has_value());
  const nlohmann::json j = report::montecarlo_json(job, records, r);
  EXPECT_TRUE(j["spearman"]["plant.truth.A[0][0]"]["reaching_time"].is_null());
  EXPECT_TRUE(j["spearman"]["settling.error_band"]["reaching_time"].is_null());
  EXPECT_EQ(j["quantiles"]["reaching_time"]["driver_verdict"], "undefined");
  EXPECT_TRUE(j["quantiles"]["reaching_time"]["driver_spearman"].is_null());
  // The defined metric: a correlation object with its n, p-value and interval.
  const nlohmann::json& defined = j["spearman"]["plant.truth.A[0][0]"]["state_deviation.x1.final"];
  ASSERT_TRUE(defined.is_object());
  EXPECT_EQ(defined["n"], 60);
  EXPECT_EQ(j["quantiles"]["state_deviation.x1.final"]["driver"], "plant.truth.A[0][0]");
  // In report.md: the never-defined metric's row of quantiles and its correlation column are
  // dashes, with n = 0; no 0.0 stands for it.
  const std::string md = report::montecarlo_markdown(job, records, r);
  EXPECT_THAT(md, HasSubstr("| reaching_time | 0 | – | – | – | – | – | – | – | – |"));
  EXPECT_THAT(md, HasSubstr("reaching_time (n = 0) |"));
  const std::size_t table = md.find("## Rank correlation");
  ASSERT_NE(table, std::string::npos);
  const std::size_t row = md.find("| settling.error_band |", table);
  ASSERT_NE(row, std::string::npos);
  const std::string line = md.substr(row, md.find('\n', row) - row);
  const std::string dash = "– |";
  EXPECT_EQ(line.substr(line.size() - dash.size()), dash) << line;
  const std::size_t end = md.find("## The ", table);
  EXPECT_THAT(md.substr(table, end - table), ::testing::Not(HasSubstr(" 0 |")));
}

TEST(MonteCarloReport, AConstantMetricHasNoCorrelation) {
  // Only the settled test's band is sampled: x1.final is the same in every sample.
  std::string text = first_order();
  text.replace(text.find("plant.params.A[0][0]"), std::string("plant.params.A[0][0]").size(),
               "settling.error_band");
  text.replace(text.find("min = -2.0\nmax = 1.0"), std::string("min = -2.0\nmax = 1.0").size(),
               "min = 0.01\nmax = 0.2");
  const compose::MonteCarloJob job =
      compose::prepare_montecarlo(config_of(text), test::real_plugins(), 30);
  std::vector<study::SampleRecord> records;
  ASSERT_TRUE(study::run_samples(job.spec, records));
  ASSERT_EQ(records.front().metrics[0], records.back().metrics[0]);
  const study::MonteCarloStatistics r = study::montecarlo_statistics(job.spec, records);
  EXPECT_EQ(r.quantiles[0].defined, 30u);
  EXPECT_FALSE(r.correlation[0][0].has_value());
  EXPECT_EQ(r.quantiles[0].values.front(), r.quantiles[0].values.back());
  const nlohmann::json j = report::montecarlo_json(job, records, r);
  EXPECT_TRUE(j["spearman"]["settling.error_band"]["state_deviation.x1.final"].is_null());
  EXPECT_THAT(report::montecarlo_markdown(job, records, r),
              HasSubstr("| settling.error_band | – |"));
}

TEST(MonteCarloReport, VerdictsThatCoincideByDefinitionShareOneRow) {
  // settled required, no bound: completed, and stable = settled = passed, once.
  std::string text = first_order();
  text.replace(text.find("settled = false\nbounds = [\"state_deviation.x1.final <= 1\"]"),
               std::string("settled = false\nbounds = [\"state_deviation.x1.final <= 1\"]").size(),
               "settled = true");
  const compose::MonteCarloJob job =
      compose::prepare_montecarlo(config_of(text), test::real_plugins(), 90);
  ASSERT_EQ(job.requirements, std::vector<std::string>{"settled"});
  std::vector<study::SampleRecord> records;
  ASSERT_TRUE(study::run_samples(job.spec, records));
  std::size_t stable = 0, completed = 0;
  for (const study::SampleRecord& s : records) {
    completed += s.outcome == "completed" ? 1 : 0;
    stable += s.outcome == "completed" && s.settled ? 1 : 0;
  }
  ASSERT_GT(stable, 0u);
  ASSERT_LT(stable, 90u) << "the test needs samples that settle and samples that do not";
  const study::MonteCarloStatistics r = study::montecarlo_statistics(job.spec, records);
  ASSERT_EQ(r.fractions.size(), 2u);
  EXPECT_EQ(r.fractions[0].what, "completed");
  EXPECT_EQ(r.fractions[0].count, completed);
  EXPECT_EQ(r.fractions[1].what, "stable (completed and settled)");
  EXPECT_EQ(r.fractions[1].count, stable);
  EXPECT_EQ(r.fractions[1].n, 90u);
  EXPECT_EQ(r.fractions[1].same_as,
            (std::vector<std::string>{"settled (required)", "passed (every requirement)"}));
  const std::string md = report::montecarlo_markdown(job, records, r);
  EXPECT_THAT(md, HasSubstr("| stable (completed and settled) = settled (required) = passed "
                            "(every requirement) | " +
                            std::to_string(stable) + " | 90 |"));
  // One row of that count in the table: no "| settled |" and no "| passed" row of its own.
  EXPECT_THAT(md, ::testing::Not(HasSubstr("| settled |")));
  EXPECT_THAT(md, ::testing::Not(HasSubstr("\n| passed")));
  const nlohmann::json j = report::montecarlo_json(job, records, r);
  EXPECT_EQ(j["fractions"].size(), 2u);
  // With a bound too, passed is its own row again, and settled still is the stable row.
  std::string bounded = text;
  bounded.replace(bounded.find("settled = true"), 14,
                  "settled = true\nbounds = [\"state_deviation.x1.final <= 1\"]");
  const compose::MonteCarloJob job2 =
      compose::prepare_montecarlo(config_of(bounded), test::real_plugins(), 90);
  std::vector<study::SampleRecord> records2;
  ASSERT_TRUE(study::run_samples(job2.spec, records2));
  const study::MonteCarloStatistics r2 = study::montecarlo_statistics(job2.spec, records2);
  ASSERT_EQ(r2.fractions.size(), 4u);
  EXPECT_EQ(r2.fractions[1].same_as, std::vector<std::string>{"settled (required)"});
  EXPECT_EQ(r2.fractions[2].what, "state_deviation.x1.final <= 1");
  EXPECT_EQ(r2.fractions[3].what, "passed (every requirement)");
}

void expect_refused(const std::string& text, const std::string& words,
                    std::optional<std::size_t> samples = std::nullopt) {
  try {
    (void)compose::prepare_montecarlo(config_of(text), test::real_plugins(), samples);
    ADD_FAILURE() << "accepted a plan that should be refused for " << words;
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(words));
  }
}

TEST(MonteCarlo, BadDistributionsAndCountsAreRefusedByName) {
  const std::string base = first_order();
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  expect_refused(with("min = -2.0\nmax = 1.0", "min = 1.0\nmax = -2.0"), "wrong order");
  expect_refused(with("distribution = \"uniform\"\nmin = -2.0\nmax = 1.0",
                      "distribution = \"normal\"\nmean = 0.0\nstd = -1.0"),
                 "std");
  expect_refused(with("distribution = \"uniform\"", "distribution = \"uniformm\""),
                 "did you mean 'uniform'");
  expect_refused(with("min = -2.0", "mean = -2.0"), "montecarlo.parameters[0]");
  expect_refused(base +
                     "\n[[montecarlo.parameters]]\nkey = \"plant.params.A[0][0]\"\n"
                     "distribution = \"uniform\"\nmin = 0.0\nmax = 1.0\n",
                 "sampled twice");
  expect_refused(with("seed = 7", "seed = 7\nsamples = 0"), "montecarlo.samples");
  expect_refused(base, "--samples", 0);
  expect_refused(with("plant.params.A[0][0]", "plant.params.A[0][1]"), "past the end");
  expect_refused(with("plant.params.A[0][0]", "reaching.rhoo"), "sample 0");
  expect_refused(with("seed = 7", "seed = 7\ncorrelation = [[1.0, 0.5], [0.5, 1.0]]"),
                 "must be 1x1");
  expect_refused(with("[montecarlo]", "[montecarl]"), "did you mean 'montecarlo'");
}

// histograms.png: each metric's axis with its unit from the plant, and a long title wrapped
// to the figure's width instead of running off its edges.
TEST(MonteCarloFigures, AxesCarryUnitsAndLongTitlesAreWrapped) {
  std::string title(300, 'x');
  for (std::size_t i = 9; i < title.size(); i += 10) title[i] = ' ';
  const std::string text = "title = \"" + title + "\"\n" + test::example2_at_4ms() + R"(
[montecarlo]
samples = 4
rank_by = "tracking.h.iae"
metrics = ["tracking.h.iae", "chatter.inputs.dE_cmd.total_variation_rate", "max_abs_error.h"]
[[montecarlo.parameters]]
key = "plant.truth.d_Zq"
distribution = "uniform"
min = -0.1
max = 0.1
)";
  const compose::MonteCarloJob job =
      compose::prepare_montecarlo(config_of(text), test::real_plugins());
  std::vector<study::SampleRecord> records;
  ASSERT_TRUE(study::run_samples(job.spec, records));
  const study::MonteCarloStatistics report = study::montecarlo_statistics(job.spec, records);
  test::TempDir dir;
  const output::FigureSet f = report::montecarlo_figure_scripts(dir.path(), job, records, report);
  ASSERT_FALSE(f.scripts.empty());
  const std::string& h = f.scripts[0].second;
  // h in ft, the elevator dE_cmd in rad.
  EXPECT_THAT(h, HasSubstr("set xlabel " + output::gnuplot_string("tracking.h.iae [ft·s]", 80)));
  EXPECT_THAT(
      h, HasSubstr("set xlabel " + output::gnuplot_string(
                                       "chatter.inputs.dE_cmd.total_variation_rate [rad/s]", 80)));
  EXPECT_THAT(h, HasSubstr("set xlabel " + output::gnuplot_string("max_abs_error.h [ft]", 80)));
  // Three panels in one 500 px column at 8 pt: title lines of at most 82 characters.
  const std::size_t at = h.find(" title \"");
  ASSERT_NE(at, std::string::npos);
  const std::string literal = h.substr(at + 7, h.find('\n', at) - at - 7);
  std::size_t from = 1, lines = 0;
  for (std::size_t nl = literal.find("\\n");; nl = literal.find("\\n", from)) {
    const std::size_t end = nl == std::string::npos ? literal.size() - 1 : nl;
    EXPECT_LE(end - from, output::title_width(500, 8)) << literal;
    ++lines;
    if (nl == std::string::npos) break;
    from = nl + 2;
  }
  EXPECT_GE(lines, 4u) << literal;  // 316 characters of title, then the sample count.
  EXPECT_LE(output::title_width(500, 8), 82u);
  EXPECT_TRUE(literal.ends_with("4 samples, a panel per metric\"")) << literal;
  for (const std::string& file : f.data) EXPECT_TRUE(std::filesystem::exists(dir.path() / file));
}

}  // namespace montecarlo_test
}  // namespace
}  // namespace smc
