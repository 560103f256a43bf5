// Monte Carlo: fractions and quantiles right on a plant whose answer is known in closed form,
// the same bits for any thread count and after an interrupt and a resume, a sample that flies
// as `smc simulate` with its keys set, and bad distributions refused by name.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/metric_paths.h>
#include <cmath>
#include <fstream>

#include <smc/compose/montecarlo_run.h>
#include <smc/compose/run_report.h>
#include <smc/compose/simulate_config.h>

#include <support/run_command.h>

namespace smc {
namespace {
namespace montecarlo_test {

using ::testing::HasSubstr;

PluginSearchPath plugins() {
  PluginSearchPath path;
  path.folders = {SMC_REAL_PLUGIN_DIR};
  return path;
}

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
      compose::prepare_montecarlo(config_of(first_order()), plugins(), n);
  std::vector<compose::SampleRecord> records;
  ASSERT_TRUE(compose::run_samples(job, records));
  ASSERT_EQ(records.size(), n);
  const compose::MonteCarloReport r = compose::montecarlo_report(job, records);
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
  const compose::MonteCarloReport::Quantiles& q = r.quantiles.at(0);
  ASSERT_EQ(q.defined, n);
  for (std::size_t i = 1; i + 1 < compose::report_quantiles().size(); ++i) {
    const double level = compose::report_quantiles()[i];
    const double spread = 4 * std::sqrt(level * (1 - level) / n);
    const auto closed = [](double u) { return std::exp(kT * (3 * u - 2)); };
    EXPECT_GE(q.values[i], closed(level - spread) * (1 - 1e-6)) << level;
    EXPECT_LE(q.values[i], closed(level + spread) * (1 + 1e-6)) << level;
  }
  // x(T) increases with a: Spearman is 1 to rounding (RK4 keeps the order), and a drives it.
  // The sampled plant.params key is the truth's.
  EXPECT_EQ(q.driver, "plant.truth.A[0][0]");
  EXPECT_GT(q.driver_rho, 0.999999);
  // The worst sample has the largest a.
  double largest = -1e9;
  for (const compose::SampleRecord& s : records) largest = std::max(largest, s.values[0]);
  EXPECT_EQ(records[r.worst.front()].values[0], largest);
}

std::string read(const std::filesystem::path& file) {
  return test::read_file(file);
}

// A title is data in report.md: a line break would end its heading and a '|' split a table cell.
TEST(MonteCarlo, TheReportTitleIsOneMarkdownLine) {
  const compose::MonteCarloJob job = compose::prepare_montecarlo(
      config_of("title = \"climb\\rand\\nsecond | line\"\n" + first_order()), plugins(), 20);
  std::vector<compose::SampleRecord> records;
  ASSERT_TRUE(compose::run_samples(job, records));
  const std::string md =
      compose::montecarlo_markdown(job, records, compose::montecarlo_report(job, records));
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
  const compose::MonteCarloJob one = compose::prepare_montecarlo(config, plugins(), 500, {}, 1);
  (void)compose::run_montecarlo(one, dir.path() / "one", false, false, notes);
  // Two threads, stopped after the first chunk, a torn line appended, then resumed.
  const compose::MonteCarloJob two = compose::prepare_montecarlo(config, plugins(), 500, {}, 2);
  std::atomic<bool> stop{false};
  const std::vector<compose::SampleRecord> partial = compose::run_montecarlo(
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
  const std::vector<compose::SampleRecord> all =
      compose::run_montecarlo(two, dir.path() / "two", false, true, notes);
  ASSERT_EQ(all.size(), 500u);
  ASSERT_TRUE(all[7].noise_seed.has_value());
  EXPECT_NE(all[7].noise_seed, all[8].noise_seed);
  for (const char* file : {"samples.csv", "report.md", "montecarlo.json", "run.json"}) {
    EXPECT_TRUE(read(dir.path() / "one" / file) == read(dir.path() / "two" / file)) << file;
  }
  // Another seed is another run: resuming it in that folder is refused.
  const compose::MonteCarloJob other = compose::prepare_montecarlo(config, plugins(), 500, 8, 2);
  try {
    (void)compose::run_montecarlo(other, dir.path() / "two", false, true, notes);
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
  const compose::MonteCarloJob job = compose::prepare_montecarlo(config, plugins(), 6);
  EXPECT_TRUE(job.flights->direct());  // Truth-only plant parameters: the nominal design flies.
  std::vector<compose::SampleRecord> records;
  ASSERT_TRUE(compose::run_samples(job, records));
  for (const compose::SampleRecord& s : records) {
    std::vector<std::string> sets = base;
    ASSERT_TRUE(s.noise_seed.has_value());
    sets.push_back("simulation.noise.seed=" + std::to_string(*s.noise_seed));
    for (std::size_t j = 0; j < s.values.size(); ++j) {
      std::string v;
      append_round_trip(v, s.values[j]);
      sets.push_back(job.setup.parameters[j].key + "=" + v);
    }
    const compose::SimulationJob alone =
        compose::prepare_simulation(compose::load_config(file, sets), plugins());
    const SimulationResult result = compose::run_simulation(alone);
    const Verdict v = compose::judge(alone, result);
    EXPECT_EQ(v.passed(), s.passed) << s.index;
    EXPECT_EQ(v.settling.settled, s.settled) << s.index;
    EXPECT_EQ(compose::outcome_name(result.outcome), s.outcome) << s.index;
    ASSERT_EQ(v.requirements.size(), s.met.size());
    for (std::size_t j = 0; j < s.met.size(); ++j) EXPECT_EQ(v.requirements[j].met, s.met[j]);
    for (std::size_t m = 0; m < job.setup.metrics.size(); ++m) {
      EXPECT_EQ(metric_value(result.metrics, job.setup.metrics[m]), s.metrics[m])
          << s.index << " " << job.setup.metrics[m];
    }
  }
}

void expect_refused(const std::string& text, const std::string& words,
                    std::optional<std::size_t> samples = std::nullopt) {
  try {
    (void)compose::prepare_montecarlo(config_of(text), plugins(), samples);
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

}  // namespace montecarlo_test
}  // namespace
}  // namespace smc
