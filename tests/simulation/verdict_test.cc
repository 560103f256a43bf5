// The three facts about a run, kept apart: completed, settled, requirements met. The settled
// test on metrics built by hand, then on real runs: a falling pendulum and the paper's ΔA
// oscillation complete but do not settle; example 2 settles; a held step is tracked without
// offset by the default nonlinear_on and missed by the paper's Eq. 21, and the verdict says so.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/metric_paths.h>
#include <smc/core/verdict.h>
#include <smc/report/run_report.h>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <simulation/sim_test_util.h>
#include <support/expect.h>

namespace smc {
namespace {
namespace verdict_test {

using ::testing::HasSubstr;

// A completed run of one tracked output x and one state x, everything at rest.
SimulationResult at_rest() {
  SimulationResult r;
  r.outcome = Outcome::kCompleted;
  r.metrics = metric_layout({"x"}, {"u"}, 1, {"x"});
  r.metrics.duration = 10.0;
  r.metrics.final_window_start = 8.0;
  ErrorMetrics& e = r.metrics.tracking[0];
  e.command_max_abs = 100.0;
  e.max_abs = 100.0;
  e.max_abs_final = 1.0;
  ErrorMetrics& x = r.metrics.states[0];
  x.max_abs = 101.0;
  x.max_rate = 50.0;
  x.max_rate_final = 0.5;
  return r;
}

TEST(Settling, TheErrorBandIsAFractionOfTheCommand) {
  SimulationResult r = at_rest();
  EXPECT_TRUE(settling(r, {}).settled);  // 1 <= 2% of 100.
  r.metrics.tracking[0].max_abs_final = 2.5;
  const Settling s = settling(r, {});
  EXPECT_FALSE(s.settled);
  EXPECT_THAT(s.reason, HasSubstr("x is up to 2.5 off its command"));
  EXPECT_THAT(s.reason, HasSubstr("band +-2"));
  SettleOptions wide;
  wide.error_band = 0.05;
  EXPECT_TRUE(settling(r, wide).settled);
}

TEST(Settling, StatesMustRestOnlyWhileTheCommandIsHeld) {
  SimulationResult r = at_rest();
  r.metrics.states[0].max_rate_final = 5.0;  // 10% of its peak rate.
  const Settling moving = settling(r, {});
  EXPECT_FALSE(moving.settled);
  EXPECT_THAT(moving.reason, HasSubstr("state 'x' still moves at up to 5"));
  r.metrics.tracking[0].command_range_final = 3.0;  // A command still moving: no rate test.
  EXPECT_TRUE(settling(r, {}).settled);
  r.metrics.tracking[0].command_range_final = 0.0;
  SettleOptions off;
  off.rate_band = 1.0;
  EXPECT_TRUE(settling(r, off).settled);
}

TEST(Settling, ARunThatStoppedDidNotSettle) {
  SimulationResult r = at_rest();
  r.outcome = Outcome::kDiverged;
  EXPECT_FALSE(settling(r, {}).settled);
  EXPECT_FALSE(judge(r, {}, {}).completed);
}

TEST(Requirements, BoundsParseAndJudge) {
  const MetricBound b = parse_bound("  max_abs_error.x <= 50 ");
  EXPECT_EQ(b.path, "max_abs_error.x");
  EXPECT_TRUE(b.at_most);
  EXPECT_EQ(b.value, 50.0);
  EXPECT_EQ(b.text(), "max_abs_error.x <= 50");
  EXPECT_FALSE(parse_bound("reaching_time>1e-3").at_most);
  EXPECT_THAT(test::message_of([] { parse_bound("max_abs_error.x = 50"); }),
              HasSubstr("has no <= or >="));
  EXPECT_THAT(test::message_of([] { parse_bound("max_abs_error.x <= fifty"); }),
              HasSubstr("'fifty' is not a finite number"));
  EXPECT_THAT(test::message_of([] { parse_bound("<= 3"); }), HasSubstr("names no metric"));

  SimulationResult r = at_rest();
  r.metrics.tracking[0].max_abs = 60.0;
  Requirements req;
  req.settled = true;
  req.bounds = {parse_bound("max_abs_error.x <= 50"), parse_bound("reaching_time <= 2")};
  const Verdict v = judge(r, {}, req);
  ASSERT_EQ(v.requirements.size(), 3u);
  EXPECT_TRUE(v.requirements[0].met);   // settled
  EXPECT_FALSE(v.requirements[1].met);  // 60 > 50
  EXPECT_FALSE(v.requirements[2].met);  // never reached: no value
  EXPECT_FALSE(v.requirements_met);
  EXPECT_FALSE(v.passed());
  r.metrics.tracking[0].max_abs = 40.0;
  r.metrics.reaching_time = 1.5;
  EXPECT_TRUE(judge(r, {}, req).passed());
  req.bounds.push_back(parse_bound("max_abs_eror.x <= 1"));
  EXPECT_THAT(test::message_of([&] { (void)judge(r, {}, req); }),
              HasSubstr("did you mean 'max_abs_error.x'?"));
}

// --- Real runs -------------------------------------------------------------------------------

Verdict judged(const std::string& example, const std::vector<std::string>& overrides = {}) {
  const compose::SimulationJob job = test::example_job(example, overrides);
  return compose::judge(job, compose::run_simulation(job));
}

TEST(Verdicts, AFallingPendulumIsNotSettled) {
  const Verdict v =
      judged("inverted_pendulum/examples/stabilize.toml", {"simulation.initial_state.theta=1.2"});
  EXPECT_TRUE(v.completed);          // It never leaves divergence_limit...
  EXPECT_FALSE(v.settling.settled);  // ...but the cart runs away.
  EXPECT_THAT(v.settling.reason, HasSubstr("still moves"));
  EXPECT_TRUE(judged("inverted_pendulum/examples/stabilize.toml").settling.settled);
}

TEST(Verdicts, ThePapersDeltaAOscillationIsNotSettledAndExample2Is) {
  const Verdict dA = judged("aircraft_longitudinal/examples/example3_dA.toml");
  EXPECT_TRUE(dA.completed);
  EXPECT_FALSE(dA.settling.settled);
  EXPECT_THAT(dA.settling.reason, HasSubstr("h is up to"));
  EXPECT_THAT(dA.settling.reason, HasSubstr("ft off its command"));
  const Verdict ex2 = judged("aircraft_longitudinal/examples/example2.toml");
  EXPECT_TRUE(ex2.passed()) << ex2.settling.reason;
}

TEST(Verdicts, RequirementsComeFromTheConfiguration) {
  const Verdict v = judged("aircraft_longitudinal/examples/example2.toml",
                           {"requirements.bounds=[\"max_abs_error.h <= 40\", "
                            "\"state_deviation.u.max_abs <= 10\"]"});
  ASSERT_EQ(v.requirements.size(), 3u);  // settled, by default, and the two bounds.
  EXPECT_TRUE(v.requirements[0].met);
  EXPECT_FALSE(v.requirements[1].met);  // 48.3 ft.
  EXPECT_TRUE(v.requirements[2].met);   // 4.66 ft/s.
  EXPECT_FALSE(v.passed());
  EXPECT_THAT(test::message_of([] {
                test::example_job("aircraft_longitudinal/examples/example2.toml",
                                  {"requirements.bounds=[\"max_abs_error.hh <= 40\"]"});
              }),
              HasSubstr("requirements.bounds: no metric 'max_abs_error.hh' (did you mean "
                        "'max_abs_error.h'?)"));
}

// A double integrator x1' = x2, x2' = u stepped to 1, through the linear plant.
compose::SimulationJob double_integrator(const std::string& nonlinear_on) {
  return test::job_from_text(
      "[plant]\nplugin = \"linear\"\n[plant.params]\nA = [[0.0, 1.0], [0.0, 0.0]]\n"
      "B = [[0.0], [1.0]]\n[surface]\ndesigner = \"pole_placement\"\npoles = [-1.0]\n"
      "[reaching]\nlaw = \"unit_vector\"\nlambda = [-2.0]\nrho = 1.0\n" +
      nonlinear_on +
      "[smoothing]\ndelta = 0.5\n[reference]\noutput = \"x1\"\nkind = \"step\"\nvalue = 1.0\n"
      "[simulation]\nt_final = 20.0\n");
}

TEST(Verdicts, AHeldStepIsTrackedByDefaultAndMissedByEq21) {
  const compose::SimulationJob on_error = double_integrator("");
  const SimulationResult tracked = compose::run_simulation(on_error);
  EXPECT_NEAR(tracked.metrics.tracking[0].final, 0.0, 1e-3);
  EXPECT_TRUE(compose::judge(on_error, tracked).passed());

  const compose::SimulationJob on_state = double_integrator("nonlinear_on = \"state\"\n");
  const SimulationResult offset = compose::run_simulation(on_state);
  EXPECT_GT(std::abs(offset.metrics.tracking[0].final), 0.1);  // Eq. 21 holds short of 1.
  const Verdict v = compose::judge(on_state, offset);
  EXPECT_TRUE(v.completed);
  EXPECT_FALSE(v.settling.settled);
  EXPECT_THAT(v.settling.reason, HasSubstr("x1 is up to"));
  // The console says so beside the numbers; the default run has nothing to warn about.
  std::ostringstream missed, held;
  report::print_run(missed, on_state, offset);
  report::print_run(held, on_error, tracked);
  EXPECT_THAT(missed.str(), HasSubstr("final e "));
  EXPECT_THAT(missed.str(), HasSubstr("WARNING      x1 ends "));
  EXPECT_THAT(missed.str(), HasSubstr("from its held command"));
  EXPECT_THAT(missed.str(), HasSubstr("(Eq. 21) leaves such an offset"));
  EXPECT_THAT(held.str(), ::testing::Not(HasSubstr("WARNING")));
}

TEST(ShippedExamples, EachDesignsAndSimulates) {
  const std::filesystem::path plants = std::filesystem::path(SMC_PROJECT_DIR) / "plants";
  std::size_t count = 0;
  for (const auto& plant : std::filesystem::directory_iterator(plants)) {
    const std::filesystem::path examples = plant.path() / "examples";
    if (!std::filesystem::is_directory(examples)) continue;
    for (const auto& file : std::filesystem::directory_iterator(examples)) {
      if (file.path().extension() != ".toml") continue;
      ++count;
      const std::string relative =
          plant.path().filename().string() + "/examples/" + file.path().filename().string();
      SCOPED_TRACE(relative);
      compose::SimulationJob job;
      ASSERT_NO_THROW(job = test::example_job(relative));
      const SimulationResult r = compose::run_simulation(job);
      EXPECT_TRUE(r.completed()) << r.message;
      for (const std::string& path : metric_paths(r.metrics)) {
        const std::optional<double> value = metric_value(r.metrics, path);
        if (value) {
          EXPECT_TRUE(std::isfinite(*value)) << path;
        }
      }
    }
  }
  EXPECT_GE(count, 10u);  // 8 aircraft, the pendulum and the linear plant's.
}

}  // namespace verdict_test
}  // namespace
}  // namespace smc
