// A run that ends off its held command says why and what to do. The unmodelled term is checked
// against what put it there: the disturbance a linear plant was given, and the closed form of
// the gravity a flexible-joint arm's linearization leaves out.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/core/unmodelled_term.h>
#include <cmath>
#include <string>
#include <vector>

#include <smc/compose/simulate_config.h>
#include <smc/report/offset_hint.h>
#include <smc/report/run_report.h>

#include "support/real_plugins.h"

namespace smc {
namespace {
namespace offset_hint_test {

using ::testing::HasSubstr;
using ::testing::Not;

compose::SimulationJob prepare(const std::string& text, const std::vector<std::string>& sets = {}) {
  compose::Config c = compose::Config::from_string(text, "offset.toml", ".");
  for (const std::string& s : sets) c.apply_override(s);
  return compose::prepare_simulation(c, test::real_plugins());
}

struct Flown {
  compose::SimulationJob job;
  SimulationResult result;
  Verdict verdict;
  std::optional<report::OffsetHint> hint;
};

Flown fly(const std::string& text, const std::vector<std::string>& sets = {}) {
  Flown f{prepare(text, sets), {}, {}, {}};
  f.result = compose::run_simulation(f.job);
  f.verdict = compose::judge(f.job, f.result);
  f.hint = report::offset_hint(f.job, f.result, f.verdict);
  return f;
}

// The shipped arm example: a link step to 1 rad designed at the origin.
const std::string kArm = R"(
[plant]
plugin = "flexible_joint"
[surface]
designer = "lqr"
[reaching]
law = "unit_vector"
lambda = [-5.0]
rho = 20.0
[smoothing]
kind = "unit_vector_delta"
delta = 0.05
[reference]
output = "q1"
kind = "step"
value = 1.0
[simulation]
t_final = 10.0
dt = 0.0005
)";

TEST(OffsetHint, GravityOnAFlexibleJointIsUnmatchedAndMatchesItsClosedForm) {
  const Flown f = fly(kArm);
  ASSERT_TRUE(f.verdict.completed);
  EXPECT_FALSE(f.verdict.settling.settled);
  EXPECT_TRUE(f.verdict.settling.steady_offset);
  ASSERT_TRUE(f.hint);
  EXPECT_EQ(f.hint->output, "q1");
  ASSERT_TRUE(f.hint->term);
  // Gravity acts on the link, the torque on the motor: none of it is in the range of B.
  EXPECT_GT(f.hint->term->unmatched_share, 1.0 - 1e-6);
  // The linearization has the gravity stiffness m g l; the truth m g l sin q1. At rest the term
  // left out is m g l (q1 − sin q1) / I on q1dot at every instant, and nothing elsewhere: its
  // mean over the final window, by the trapezoid rule on the logged rows.
  const Trajectory& t = f.result.trajectory;
  const double mgl = 0.5 * 9.81 * 0.6, inertia = 0.2;
  const auto gravity_left_out = [&](Eigen::Index k) {
    const double q1 = t.data(k, 1);  // column 1 is q1
    return mgl * (q1 - std::sin(q1)) / inertia;
  };
  double integral = 0.0, span = 0.0;
  for (Eigen::Index k = 0; k + 1 < t.data.rows(); ++k) {
    if (t.data(k, 0) < f.result.metrics.final_window_start) continue;
    const double h = t.data(k + 1, 0) - t.data(k, 0);
    integral += 0.5 * h * (gravity_left_out(k) + gravity_left_out(k + 1));
    span += h;
  }
  EXPECT_NEAR(f.hint->term->d(1), integral / span, 1e-6);
  EXPECT_NEAR(f.hint->term->d(0), 0.0, 1e-6);
  EXPECT_NEAR(f.hint->term->d(2), 0.0, 1e-6);
  EXPECT_THAT(f.hint->cause, HasSubstr("unmatched"));
  EXPECT_THAT(f.hint->cause, HasSubstr("q1dot"));
  ASSERT_GE(f.hint->remedies.size(), 2u);
  EXPECT_THAT(f.hint->remedies[0], HasSubstr("[plant.trim] with q1 = 1"));
  EXPECT_THAT(f.hint->remedies[1], HasSubstr("integral action"));

  // The console and summary.json say it.
  std::ostringstream console;
  report::print_run(console, f.job, f.result);
  EXPECT_THAT(console.str(), HasSubstr("likely cause"));
  EXPECT_THAT(console.str(), HasSubstr("remedies     1. [plant.trim] with q1 = 1"));
  // The chatter figures carry the input's unit per second.
  EXPECT_THAT(console.str(), ::testing::ContainsRegex("total variation [0-9.e+-]+ N·m/s"));
  const nlohmann::json summary = report::summary_json(f.job, f.result);
  EXPECT_EQ(summary["offset"]["output"], "q1");
  EXPECT_GT(summary["offset"]["unmatched_share"].get<double>(), 0.999);
}

TEST(OffsetHint, TheTrimRemedyRemovesTheOffsetAtTheSetPoint) {
  // From hanging down, as step.toml flies, with the design about the set point.
  const Flown f = fly(kArm + "[plant.trim]\nq1 = 1.0\n",
                      {"simulation.initial_state.q1=0", "simulation.initial_state.q2=0"});
  ASSERT_TRUE(f.job.operating.trim);
  EXPECT_GT(f.result.metrics.tracking.at(0).max_abs, 0.99);  // it did fly the whole step
  EXPECT_TRUE(f.verdict.settling.settled) << f.verdict.settling.reason;
  EXPECT_FALSE(f.hint);
  EXPECT_LT(std::abs(f.result.metrics.tracking.at(0).final), 1e-3);
}

// A linear double integrator with friction-free unit mass: the linear model is exact, so the
// only unmodelled term is the disturbance, and d must equal C v.
const std::string kLinear = R"(
[plant]
plugin = "linear"
[plant.params]
A = [[0.0, 1.0], [0.0, 0.0]]
B = [[0.0], [1.0]]
state_names = ["x", "v"]
input_names = ["u"]
[surface]
designer = "pole_placement"
poles = [-1.0]
[reaching]
law = "unit_vector"
lambda = [-5.0]
rho = 1.0
[smoothing]
kind = "unit_vector_delta"
delta = 2.0
[reference]
output = "x"
kind = "step"
value = 1.0
[simulation]
t_final = 20.0
dt = 0.001
[simulation.disturbance]
kind = "step"
value = 0.5
)";

TEST(OffsetHint, AMatchedDisturbanceIsFoundAndPricedInInputUnits) {
  const Flown f = fly(kLinear + "C = [0.0, 1.0]\n");
  ASSERT_TRUE(f.verdict.settling.steady_offset) << f.verdict.settling.reason;
  ASSERT_TRUE(f.hint && f.hint->term);
  EXPECT_NEAR(f.hint->term->d(0), 0.0, 1e-9);
  EXPECT_NEAR(f.hint->term->d(1), 0.5, 1e-9);
  EXPECT_LT(f.hint->term->unmatched_share, 1e-9);
  EXPECT_NEAR(f.hint->term->input(0), -0.5, 1e-9);  // B u = −C v cancels it.
  EXPECT_THAT(f.hint->cause, HasSubstr("matched"));
  EXPECT_THAT(f.hint->cause, HasSubstr("[simulation.disturbance]"));
  EXPECT_THAT(f.hint->remedies.at(0), HasSubstr("switching gain"));
}

TEST(OffsetHint, AnUnmatchedDisturbanceIsFoundAsSuch) {
  const Flown f = fly(kLinear + "C = [1.0, 0.0]\n");
  ASSERT_TRUE(f.verdict.settling.steady_offset) << f.verdict.settling.reason;
  ASSERT_TRUE(f.hint && f.hint->term);
  EXPECT_NEAR(f.hint->term->d(0), 0.5, 1e-9);
  EXPECT_NEAR(f.hint->term->d(1), 0.0, 1e-9);
  EXPECT_GT(f.hint->term->unmatched_share, 1.0 - 1e-9);
  EXPECT_THAT(f.hint->cause, HasSubstr("unmatched"));
  EXPECT_THAT(f.hint->remedies.at(0), HasSubstr("[plant.trim] with x = 1"));
}

TEST(OffsetHint, NoHintForARunStillMovingOrSettled) {
  // Cut short, the arm still swings: not a steady offset, whatever the error.
  const Flown moving = fly(kArm, {"simulation.t_final=0.5"});
  EXPECT_FALSE(moving.verdict.settling.settled);
  EXPECT_FALSE(moving.verdict.settling.steady_offset);
  EXPECT_FALSE(moving.hint);
  const Flown settled = fly(kLinear + "C = [0.0, 1.0]\n", {"smoothing.delta=0.001"});
  EXPECT_TRUE(settled.verdict.settling.settled) << settled.verdict.settling.reason;
  EXPECT_FALSE(settled.hint);
}

// Without [reference] the run regulates to the operating point, and says so; started there
// with nothing to disturb it, it says that nothing moves, and why.
TEST(RunReport, WithoutACommandItSaysItRegulates) {
  std::string text = kArm;
  text.erase(text.find("[reference]"), text.find("[simulation]") - text.find("[reference]"));
  const Flown still = fly(text);
  std::ostringstream console;
  report::print_run(console, still.job, still.result);
  EXPECT_THAT(console.str(), HasSubstr("command      none: regulating to the operating point; the "
                                       "run starts there and nothing disturbs it"));
  EXPECT_THAT(console.str(), HasSubstr("s = 0 throughout"));
  EXPECT_THAT(console.str(), Not(HasSubstr("||s|| <= 0 from then on")));
  const Flown moved = fly(text, {"simulation.initial_state.q1=0.2"});
  std::ostringstream console2;
  report::print_run(console2, moved.job, moved.result);
  EXPECT_THAT(console2.str(), HasSubstr("command      none: regulating to the operating point\n"));
}

// The identity itself on a made-up trajectory: x moves at a constant rate, u is held.
TEST(UnmodelledTerm, IsTheMeanRateLessTheLinearModel) {
  LinearModel model;
  model.A = Eigen::MatrixXd{{-1.0, 2.0}, {0.5, -3.0}};
  model.B = Eigen::MatrixXd{{1.0}, {1.0}};
  model.state_names = {"a", "b"};
  model.input_names = {"u"};
  const OperatingPoint op{Eigen::Vector2d(0.1, -0.2), Eigen::VectorXd::Constant(1, 0.3)};
  SimulationResult run;
  Trajectory& t = run.trajectory;
  t.columns = {"t", "a", "b", "u", "actual_u"};
  t.data.resize(11, 5);
  const Eigen::Vector2d x0(1.0, 2.0), rate(0.4, -0.6);
  for (int k = 0; k <= 10; ++k) {
    const double time = 0.1 * k;
    t.data.row(k) << time, x0(0) + rate(0) * time, x0(1) + rate(1) * time, 99.0, 0.7;
  }
  run.metrics.final_window_start = 0.5;  // rows t = 0.5 ... 1.0
  run.metrics.states.resize(2);
  run.metrics.states[0].name = "a";
  run.metrics.states[0].max_rate = 0.4;
  run.metrics.states[1].name = "b";
  run.metrics.states[1].max_rate = 0.6;
  const auto term = unmodelled_term(model, op, run);
  ASSERT_TRUE(term);
  const Eigen::Vector2d x_mean = x0 + rate * 0.75 - op.x;
  const Eigen::Vector2d expected = rate - model.A * x_mean - model.B * (0.7 - 0.3);
  EXPECT_NEAR((term->d - expected).norm(), 0.0, 1e-12);
  // B = [1, 1]: the matched part is the mean of the entries, the rest is unmatched.
  const double matched = 0.5 * (expected(0) + expected(1));
  EXPECT_NEAR(term->input(0), -matched, 1e-12);
  EXPECT_NEAR((term->unmatched - (expected - Eigen::Vector2d::Constant(matched))).norm(), 0.0,
              1e-12);
  // Against the fastest each state moves: the larger of |d_a| / 0.4 and |d_b| / 0.6.
  EXPECT_NEAR(term->relative_size,
              std::max(std::abs(expected(0)) / 0.4, std::abs(expected(1)) / 0.6), 1e-12);
  run.metrics.final_window_start = 0.95;
  EXPECT_FALSE(unmodelled_term(model, op, run));  // one row only
  run.metrics.final_window_start = 0.5;
  t.columns[4] = "u_actual";
  EXPECT_THROW(unmodelled_term(model, op, run), InvalidArgument);
}

}  // namespace offset_hint_test
}  // namespace
}  // namespace smc
