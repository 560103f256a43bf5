// The tuner on the paper's example 2: against an independent brute-force grid of single
// simulations, bit-reproducible for any thread count, and every bad [tune] refused by name.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/format.h>
#include <smc/core/metric_paths.h>
#include <smc/core/verdict.h>
#include <atomic>
#include <cmath>
#include <limits>

#include <smc/compose/config.h>
#include <smc/compose/simulate_config.h>
#include <smc/compose/tune_run.h>
#include <smc/compose/tune_worst.h>
#include <smc/report/tune_files.h>
#include <smc/report/tune_report.h>
#include <smc/report/tuned_toml.h>

#include "support/example2.h"
#include "support/expect.h"
#include "support/real_plugins.h"

namespace smc {
namespace {
namespace tune_test {

using ::testing::HasSubstr;

// Example 2 (examples/example2.toml) with the paper's requirements, on two scenarios, at a
// 4 ms step (a quarter of the flights' cost, which matters under the sanitizers): the tuner and
// every independent check below fly this same configuration.
const std::string kBase = test::example2_at_4ms();

const char* kTune = R"(
[tune]
global_evaluations = 50
local_evaluations = 24
[[tune.variables]]
key = "reaching.rho"
min = 0
max = 20
[[tune.variables]]
key = "smoothing.delta"
min = 0.05
max = 2
log = true
[[tune.scenarios]]
name = "nominal"
[[tune.scenarios]]
name = "dB25"
set = { "plant.params.dB_LO" = -0.25 }
)";

std::string exact(double v) {
  std::string out;
  append_round_trip(out, v);
  return out;
}

compose::Config config(const std::string& text) {
  return compose::Config::from_string(text, "<test>", SMC_PROJECT_DIR);
}

compose::TuneJob job(const std::string& tune = kTune, std::size_t threads = 0) {
  return compose::prepare_tune(config(std::string(kBase) + tune), test::real_plugins(),
                               std::nullopt, threads);
}

// One grid point scored as the manual defines it, from plain simulations of the
// configuration: the worst scenario's Σ TV rate / input range, feasible when every scenario
// completes, settles and meets both bounds.
struct GridPoint {
  double objective = 0.0;
  bool feasible = true;
};

GridPoint grid_point(double rho, double delta) {
  GridPoint g;
  const double range = 0.261799387799 + 0.436332312999;  // dE_cmd, 15 to -25 degrees.
  for (const char* dB : {"0", "-0.25"}) {
    compose::Config c = config(kBase);
    c.apply_override("reaching.rho=" + exact(rho));
    c.apply_override("smoothing.delta=" + exact(delta));
    c.apply_override(std::string("plant.params.dB_LO=") + dB);
    const compose::SimulationJob j = compose::prepare_simulation(c, test::real_plugins());
    const SimulationResult r = compose::run_simulation(j);
    const Verdict v = compose::judge(j, r);
    g.feasible = g.feasible && v.passed();
    const double f =
        *metric_value(r.metrics, "chatter.inputs.dE_cmd.total_variation_rate") / range +
        *metric_value(r.metrics, "chatter.inputs.dTH_cmd.total_variation_rate");
    g.objective = std::max(g.objective, f);
  }
  return g;
}

TEST(Tune, BeatsOrMatchesABruteForceGridWithAThirdOfItsEvaluations) {
  const compose::TuneJob j = job();
  const study::TuneResult r = compose::run_tune(j);
  ASSERT_TRUE(r.best.feasible) << compose::tuning_verdict(j, r);
  double best = std::numeric_limits<double>::infinity();
  constexpr int kSide = 15;
  for (int a = 0; a < kSide; ++a) {
    for (int b = 0; b < kSide; ++b) {
      const double rho = 20.0 * a / (kSide - 1);
      const double delta = 0.05 * std::pow(2.0 / 0.05, static_cast<double>(b) / (kSide - 1));
      const GridPoint g = grid_point(rho, delta);
      if (g.feasible) best = std::min(best, g.objective);
    }
  }
  ASSERT_TRUE(std::isfinite(best)) << "no feasible grid point";
  EXPECT_LE(r.best.objective, 1.05 * best);
  EXPECT_LE(r.evaluations, kSide * kSide / 3);
  // The tuner's own score of its point is the grid's score of it.
  const GridPoint again = grid_point(r.best.values[0], r.best.values[1]);
  EXPECT_TRUE(again.feasible);
  EXPECT_NEAR(again.objective, r.best.objective, 1e-12 * again.objective);
}

TEST(Tune, TheSameSeedGivesTheSameBitsWithOneAndTwoThreads) {
  const compose::TuneJob one = job(kTune, 1);
  const compose::TuneJob two = job(kTune, 2);
  const study::TuneResult a = compose::run_tune(one);
  const study::TuneResult b = compose::run_tune(two);
  ASSERT_EQ(a.optimizer.history.size(), b.optimizer.history.size());
  for (std::size_t i = 0; i < a.optimizer.history.size(); ++i) {
    EXPECT_EQ(a.optimizer.history[i].x, b.optimizer.history[i].x) << i;
    EXPECT_EQ(a.optimizer.history[i].value.objective, b.optimizer.history[i].value.objective);
  }
  EXPECT_EQ(a.best.values, b.best.values);
  EXPECT_EQ(report::tuned_toml(one, a), report::tuned_toml(two, b));
}

TEST(Tune, NoiseFollowsTheTuningSeedAndTheScenarioWhateverTheThreads) {
  const std::string noisy = std::string(kBase) +
                            "[simulation.noise]\nstd = { q = 0.0005, alpha = 0.0005 }\n"
                            "bandwidth_hz = 25.0\n";
  std::string short_tune = kTune;
  short_tune.replace(short_tune.find("global_evaluations = 50"), 23, "global_evaluations = 20");
  const auto run = [&](std::size_t threads, std::uint64_t seed) {
    const compose::TuneJob j =
        compose::prepare_tune(config(noisy + short_tune), test::real_plugins(), seed, threads);
    return std::make_pair(compose::run_tune(j), j.scenarios);
  };
  const auto [one, scenarios] = run(1, 5);
  const auto [three, unused] = run(3, 5);
  ASSERT_EQ(one.optimizer.history.size(), three.optimizer.history.size());
  for (std::size_t i = 0; i < one.optimizer.history.size(); ++i) {
    EXPECT_EQ(one.optimizer.history[i].value.objective, three.optimizer.history[i].value.objective);
  }
  // Each scenario flies the seed derived from the tuning's seed and its index.
  for (std::size_t k = 0; k < scenarios->size(); ++k) {
    EXPECT_EQ(scenarios->job(k).options.noise.seed,
              static_cast<std::uint64_t>(compose::noise_seed(5, k)));
  }
  EXPECT_NE(compose::noise_seed(5, 0), compose::noise_seed(5, 1));
  EXPECT_NE(compose::noise_seed(5, 0), compose::noise_seed(6, 0));
  // Another seed is other noise: the start point scores differently.
  const auto [other, unused2] = run(1, 6);
  EXPECT_NE(one.start.objective, other.start.objective);
}

TEST(Tune, StoppedBeforeTheSearchScoresAnythingTheBestPointIsTheStart) {
  // A Ctrl-C while the job is prepared: the flag is set before run_tune() begins.
  const compose::TuneJob tuning = job(kTune, 1);
  const std::atomic<bool> stop{true};
  const study::TuneResult r = compose::run_tune(tuning, {}, &stop);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.best.values, r.start.values);
  EXPECT_EQ(r.best.objective, r.start.objective);
  EXPECT_LE(r.evaluations, 1);
}

TEST(Tune, TheDirectRouteFliesWhatTheConfigurationSays) {
  const compose::TuneJob j = job();
  ASSERT_TRUE(j.scenarios->direct());
  const std::vector<double> values{3.7, 0.21};
  for (std::size_t k = 0; k < j.scenarios->size(); ++k) {
    const study::Flight direct = j.scenarios->fly(k, values, 0);
    compose::SimulationJob configured = j.scenarios->job_at(k, values);
    configured.metrics.spectral = false;  // As the tuner flies it: nothing here reads it.
    const SimulationResult r = compose::run_simulation(configured);
    EXPECT_EQ(metric_paths(direct.result.metrics), metric_paths(r.metrics));
    for (const std::string& path : metric_paths(r.metrics)) {
      EXPECT_EQ(metric_value(direct.result.metrics, path), metric_value(r.metrics, path)) << path;
    }
  }
}

TEST(Tune, AnImpossibleBoundEndsWithTheLeastViolatingPointAndWhatBinds) {
  std::string tune = kTune;
  tune.insert(tune.find("[tune]\n") + 7, "constraints = [\"max_abs_error.h <= 0.001\"]\n");
  compose::Config c = config(std::string(kBase) + tune);
  const compose::TuneJob j = compose::prepare_tune(c, test::real_plugins());
  const study::TuneResult r = compose::run_tune(j);
  EXPECT_FALSE(r.best.feasible);
  const std::string verdict = compose::tuning_verdict(j, r);
  EXPECT_THAT(verdict, HasSubstr("no feasible point found"));
  EXPECT_THAT(verdict, HasSubstr("max_abs_error.h <= 0.001"));
  // The least-violating point is the least violating of the history.
  for (const study::HistoryEntry& e : r.optimizer.history)
    EXPECT_GE(e.violation, r.optimizer.best.violation);
}

TEST(Tune, TheBoxSearchFindsAtLeastTheWorstOfAGridOfSingleSimulations) {
  std::string tune = kTune;
  tune.insert(
      tune.find("[[tune.variables]]"),
      "[tune.worst_case]\nbox = { \"plant.params.dB_LO\" = [-0.4, 0.0] }\nevaluations = 30\n");
  const compose::TuneJob j = job(tune);
  ASSERT_EQ(j.setup.worst_case.box.size(), 1u);
  // The paper's gains, which miss the speed bound as control effectiveness falls.
  const compose::WorstCaseRound found = compose::search_box(j, {10.0, 0.5});
  double grid = 0.0;
  for (int i = 0; i <= 8; ++i) {
    compose::Config c = config(std::string(kBase));
    c.apply_override("plant.params.dB_LO=" + exact(-0.4 * i / 8.0));
    const compose::SimulationJob sim = compose::prepare_simulation(c, test::real_plugins());
    const SimulationResult r = compose::run_simulation(sim);
    const double u = *metric_value(r.metrics, "state_deviation.u.max_abs");
    const double h = *metric_value(r.metrics, "max_abs_error.h");
    grid = std::max(
        {grid, (u - 10.0) / 10.0, (h - 50.0) / 50.0, settling(r, sim.settle).excess - 1.0});
  }
  ASSERT_GT(grid, 0.0) << "the paper's gains meet the bounds over the whole box";
  EXPECT_GE(found.violation, 0.95 * grid);
  EXPECT_LE(found.evaluations, 30);
  EXPECT_GE(found.parameters[0], -0.4);
  EXPECT_LE(found.parameters[0], 0.0);
}

TEST(Tune, TheWorstCaseLoopEndsFeasibleOnWhatItAddedOrSaysWhy) {
  std::string tune = kTune;
  tune.insert(tune.find("[[tune.variables]]"),
              "[tune.worst_case]\nbox = { \"plant.params.dB_LO\" = [-0.3, 0.0] }\n"
              "evaluations = 20\nrounds = 2\n");
  compose::TuneJob j = job(tune);
  const std::size_t given = j.scenarios->size();
  compose::WorstCaseSearch search;
  const study::TuneResult r = compose::tune_worst_case(j, search);
  ASSERT_FALSE(search.rounds.empty());
  std::size_t added = 0;
  for (const compose::WorstCaseRound& round : search.rounds) added += round.added.empty() ? 0 : 1;
  EXPECT_EQ(j.scenarios->size(), given + added);
  EXPECT_EQ(r.best.scenarios.size(), j.scenarios->size());  // The last tuning flew them all.
  if (search.stopped_because == "no violating point") {
    EXPECT_TRUE(r.best.feasible);
    EXPECT_LE(search.rounds.back().violation, j.setup.spec.optimizer.tolerance);
  } else {
    EXPECT_THAT(search.stopped_because,
                AnyOf(HasSubstr("rounds used up"), HasSubstr("no feasible point")));
  }
}

TEST(Tune, EveryBadSpecificationIsRefusedByName) {
  const auto refused = [&](const std::string& tune) {
    return test::message_of([&] {
      (void)compose::prepare_tune(config(std::string(kBase) + tune), test::real_plugins());
    });
  };
  const std::string rho = "[[tune.variables]]\nkey = \"reaching.rho\"\nmin = 0\nmax = 20\n";
  EXPECT_THAT(refused("[[tune.variables]]\nkey = \"reaching.rhoo\"\nmin = 0\nmax = 1\n"),
              AllOf(HasSubstr("tune.variables[0]"), HasSubstr("rho")));
  EXPECT_THAT(refused("[[tune.variables]]\nkey = \"reaching.nonlinear_on\"\nmin = 0\nmax = 1\n"),
              HasSubstr("a string, not a number"));
  EXPECT_THAT(refused("[[tune.variables]]\nkey = \"reaching.lambda\"\nmin = -9\nmax = -1\n"),
              HasSubstr("name one element, e.g. reaching.lambda[0]"));
  EXPECT_THAT(refused("[[tune.variables]]\nkey = \"reaching.rho\"\nmin = 5\nmax = 5\n"),
              AllOf(HasSubstr("tune.variables[0]"), HasSubstr("must be below the upper bound")));
  EXPECT_THAT(
      refused("[[tune.variables]]\nkey = \"smoothing.delta\"\nmin = 0\nmax = 2\nlog = true\n"),
      HasSubstr("a log scale needs bounds > 0"));
  EXPECT_THAT(refused("[tune]\nscenarios = []\n" + rho), HasSubstr("tune.scenarios: is empty"));
  EXPECT_THAT(
      refused(rho + "[[tune.scenarios]]\nname = \"x\"\nset = { \"plant.params.dB_L0\" = -0.2 }\n"),
      AllOf(HasSubstr("tune.scenarios[0] ('x')"), HasSubstr("dB_LO")));
  EXPECT_THAT(refused("[tune]\nglobal = \"GN_FOO\"\n" + rho),
              AllOf(HasSubstr("tune.global"), HasSubstr("NLopt has no such algorithm")));
  EXPECT_THAT(refused("[tune]\nconstraints = [\"max_abs_error.hh <= 1\"]\n" + rho),
              AllOf(HasSubstr("tune.constraints"), HasSubstr("max_abs_error.h")));
  EXPECT_THAT(
      refused(rho + "[[tune.objective]]\nmetric = \"chatter.inputs.dE.total_variation_rate\"\n"),
      AllOf(HasSubstr("tune.objective[0].metric"), HasSubstr("dE_cmd")));
  EXPECT_THAT(refused("[tune]\nseed = 1\n"), HasSubstr("give at least one"));
  EXPECT_THAT(refused(rho + "[[tune.objective]]\nmetric = "
                            "\"chatter.inputs.dE_cmd.total_variation_rate\"\nscale = 0\n"),
              AllOf(HasSubstr("tune.objective[0]"), HasSubstr("the scale must be > 0")));
  EXPECT_THAT(refused("[tune]\nrhoo = 1\n" + rho), HasSubstr("unknown key 'rhoo' in [tune]"));
  EXPECT_THAT(refused("[tune.worst_case]\nbox = { \"plant.params.dB_LO\" = [0.0, -0.3] }\n" + rho),
              HasSubstr("must be [low, high] with low < high"));
  EXPECT_THAT(refused("[tune.worst_case]\nevaluations = 5\n" + rho),
              HasSubstr("tune.worst_case.box: give the uncertain parameters"));
}

}  // namespace tune_test
}  // namespace
}  // namespace smc
