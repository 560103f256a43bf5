// Integral action ([surface] integral = true) on the flexible_joint plugin, a gravity-loaded
// arm: the link steps to 1 rad, and a constant load acts on the motor (matched) or on the link
// (unmatched). Without integral action each leaves a steady offset; with it, the final error
// is zero to rounding. Also: the design identities on the augmented model, the controller
// against an independent integration of r - H x, and each refusal.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/integral_action.h>
#include <smc/core/reference.h>
#include <smc/study/evaluate.h>
#include <cmath>
#include <limits>

#include <smc/compose/config.h>
#include <smc/compose/simulate_config.h>

#include "support/real_plugins.h"

namespace smc {
namespace {
namespace integral_action_test {

using ::testing::HasSubstr;

// plants/flexible_joint/examples/step.toml without a file; `integral` on or off.
study::Problem link_step(bool integral, double t_final = 40.0) {
  study::Problem p;
  p.designer = {"lqr", {}};
  p.law = {"unit_vector", {}};
  p.law.parameters.set("lambda", Eigen::VectorXd(Eigen::VectorXd::Constant(1, -5.0)));
  p.law.parameters.set("rho", 20.0);
  p.smoothing = {"unit_vector_delta", {}};
  p.smoothing.parameters.set("delta", 0.05);
  p.tracked_outputs = {"q1"};
  p.integral = integral;
  p.reference = study::Choice{"step", {}};
  p.reference->parameters.set("value", 1.0);
  p.simulation.t_final = t_final;
  p.simulation.dt = 0.0005;
  return p;
}

// A constant load of `size` through C (one entry per state of q1, q1dot, q2, q2dot).
Disturbance load(const Eigen::Vector4d& C, double size) {
  ParameterSet step;
  step.set("value", size);
  return {find_component(references(), "step", "signal").build(step), -1, C};
}

double final_error(const study::Problem& p) {
  const study::PreparedProblem prepared(load_plant("flexible_joint", {}, test::real_plugins()), p);
  const SimulationResult r = study::evaluate(prepared, {}).result;
  EXPECT_TRUE(r.completed()) << r.message;
  return r.metrics.tracking.at(0).final;
}

TEST(IntegralAction, GravityLeavesNoOffset) {
  // Designed at the origin (hanging down): gravity at 1 rad is unmatched and unmodelled.
  const double without = final_error(link_step(false));
  const double with = final_error(link_step(true));
  EXPECT_GT(std::abs(without), 0.05) << "the plain design should end short of the command";
  EXPECT_LT(std::abs(with), 1e-9) << "integral action should leave no offset";
}

TEST(IntegralAction, AConstantLoadMatchedOrNotLeavesNoOffset) {
  for (const Eigen::Vector4d& C : {Eigen::Vector4d(0, 0, 0, 1), Eigen::Vector4d(0, 1, 0, 0)}) {
    study::Problem off = link_step(false), on = link_step(true);
    TrimSpec at_command;
    at_command.fixed = {{"q1", 1.0}};
    off.trim = on.trim = at_command;  // Gravity is then modelled; the load is not.
    off.simulation.disturbance = on.simulation.disturbance = load(C, 2.0);
    const double without = final_error(off);
    const double with = final_error(on);
    EXPECT_GT(std::abs(without), 0.02) << "C = " << C.transpose();
    EXPECT_LT(std::abs(with), 1e-9) << "C = " << C.transpose();
  }
}

TEST(IntegralAction, TheAugmentedDesignMeetsItsIdentities) {
  for (const char* designer : {"lqr", "pole_placement"}) {
    study::Problem p = link_step(true);
    p.designer = {designer, {}};
    if (std::string(designer) == "pole_placement") {
      p.designer.parameters.set("poles",
                                Eigen::VectorXcd(Eigen::Vector4cd(-2.0, -3.0, -4.0, -5.0)));
    }
    const study::PreparedProblem prepared(load_plant("flexible_joint", {}, test::real_plugins()),
                                          p);
    const Design& d = prepared.design();
    ASSERT_TRUE(d.integral.has_value());
    const LinearModel& plant = prepared.model();
    const Eigen::Index n = plant.num_states();
    ASSERT_EQ(d.model.num_states(), n + 1);
    EXPECT_EQ(d.model.state_names.front(), "int_q1");
    // [ẋ_r; ẋ] = [0 −H; 0 A][x_r; x] + [0; B] u, H selecting q1.
    EXPECT_TRUE(d.model.A.bottomRightCorner(n, n) == plant.A);
    EXPECT_TRUE(d.model.A.topRightCorner(1, n) == -output_matrix(plant, {"q1"}));
    EXPECT_TRUE(d.model.A.col(0).isZero(0.0));
    EXPECT_TRUE(d.model.B.topRows(1).isZero(0.0));
    // The reaching identity G (A_a + B_a L) = Φ G, and a stable augmented loop.
    const Eigen::MatrixXd lhs = d.surface.G * (d.model.A + d.model.B * d.L);
    EXPECT_LT((lhs - d.Phi * d.surface.G).norm(), 1e-9 * (1.0 + lhs.norm())) << designer;
    EXPECT_LT(d.closed_loop_poles.real().maxCoeff(), 0.0) << designer;
    // A unit command is held at rest with the integral at zero: A_a x_ss + B_a (L x_ss + F)
    // + [1; 0] = 0 and H x_ss = 1, with x_ss = [0; X].
    ASSERT_TRUE(d.feedforward.has_value());
    const Eigen::MatrixXd x_ss = d.feedforward->x_ss;
    EXPECT_EQ(x_ss(0, 0), 0.0);
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n + 1, 1);
    E(0, 0) = 1.0;
    const Eigen::MatrixXd rest = d.model.A * x_ss + d.model.B * (d.L * x_ss + d.feedforward->F) + E;
    EXPECT_LT(rest.norm(), 1e-9) << designer;
    EXPECT_NEAR((d.feedforward->H * x_ss)(0, 0), 1.0, 1e-12);
  }
}

TEST(IntegralAction, TheControllerIntegratesTheErrorAtEachSample) {
  const study::PreparedProblem prepared(load_plant("flexible_joint", {}, test::real_plugins()),
                                        link_step(true));
  const Design& d = prepared.design();
  // The study's controller is the wrapper, with the plant's limits of ±10 N·m.
  EXPECT_THAT(study::make_controller(prepared.problem(), d)->describe(),
              HasSubstr("with integral action on the tracked output"));
  ASSERT_EQ(d.integral->limits.max, std::vector<double>{10.0});
  // The same gains without the wrapper, fed [x_r; x] with x_r integrated here (no limits:
  // the integral always runs; TheIntegralHoldsWhileACommandSaturates checks the limits).
  Design bare = d;
  bare.integral.reset();
  std::unique_ptr<Controller> inner = study::make_controller(prepared.problem(), bare);
  std::unique_ptr<Controller> c = make_integral_action_controller(
      d.integral->H, study::make_controller(prepared.problem(), bare));
  ASSERT_EQ(c->num_states(), 4);
  ASSERT_EQ(inner->num_states(), 5);
  const double Ts = 0.01;
  double x_r = 0.0;
  Eigen::VectorXd u(1), s(1), u_ref(1), s_ref(1), xa(5), r(1);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector4d x(std::sin(0.1 * k), std::cos(0.07 * k), 0.3 * std::sin(0.05 * k), 0.1);
    r(0) = 1.0 + 0.01 * k;
    c->sample(x, r, Ts, u, s);
    xa << x_r, x;
    inner->sample(xa, r, Ts, u_ref, s_ref);
    ASSERT_EQ(u(0), u_ref(0)) << "sample " << k;
    ASSERT_EQ(s(0), s_ref(0)) << "sample " << k;
    x_r += Ts * (r(0) - x(0));
  }
  EXPECT_GT(std::abs(x_r), 1.0);  // The integral moved, so the check above saw it.
  c->reset();
  c->sample(Eigen::Vector4d::Zero(), r, Ts, u, s);
  xa.setZero();
  inner->reset();
  inner->sample(xa, r, Ts, u_ref, s_ref);
  EXPECT_EQ(u(0), u_ref(0)) << "reset() clears the integral";
}

double example_final_error(const std::string& file) {
  const compose::Config config = compose::Config::from_file(
      std::string(SMC_PROJECT_DIR) + "/plants/aircraft_longitudinal/examples/" + file);
  const compose::SimulationJob job = compose::prepare_simulation(config, test::real_plugins());
  const SimulationResult r = compose::run_simulation(job);
  EXPECT_TRUE(r.completed()) << file << ": " << r.message;
  return r.metrics.tracking.at(0).final;
}

TEST(IntegralAction, TheAircraftOfExample2EndsOnItsCommand) {
  // Example 2 (Eq. 21) holds an offset of its own; the integral of h's error removes it.
  const double without = example_final_error("example2.toml");
  const double with = example_final_error("example2_integral.toml");
  EXPECT_GT(std::abs(without), 1.0) << "ft";
  EXPECT_LT(std::abs(with), 1e-8) << "ft, of a 200 ft command";
}

TEST(IntegralAction, TheIntegralHoldsWhileACommandSaturates) {
  const study::PreparedProblem prepared(load_plant("flexible_joint", {}, test::real_plugins()),
                                        link_step(true));
  Design bare = prepared.design();
  bare.integral.reset();
  std::unique_ptr<Controller> inner = study::make_controller(prepared.problem(), bare);
  const Eigen::MatrixXd H = prepared.design().integral->H;
  // Limits of ±1 N·m: beyond them the integral must stay where it is.
  std::unique_ptr<Controller> c = make_integral_action_controller(
      H, study::make_controller(prepared.problem(), bare), InputLimits{{-1.0}, {1.0}});
  const double Ts = 0.01;
  double x_r = 0.0;
  int held = 0, integrated = 0;
  Eigen::VectorXd u(1), s(1), u_ref(1), s_ref(1), xa(5), r(1);
  r(0) = 1.0;
  for (int k = 0; k < 400; ++k) {
    const double a = 0.02 * (k % 100);  // Large and small errors in turn.
    const Eigen::Vector4d x(a, 0.0, a, 0.0);
    c->sample(x, r, Ts, u, s);
    xa << x_r, x;
    inner->sample(xa, r, Ts, u_ref, s_ref);
    ASSERT_EQ(u(0), u_ref(0)) << "sample " << k;
    if (std::abs(u(0)) > 1.0) {
      ++held;
    } else {
      x_r += Ts * (r(0) - x(0));
      ++integrated;
    }
  }
  EXPECT_GT(held, 10);
  EXPECT_GT(integrated, 10);
  // With the linear part's columns on x_r, a saturated command holds the integral only while
  // the step would push it further out; the other way, the integral unwinds.
  const Eigen::MatrixXd L_r = prepared.design().L.leftCols(1);
  std::unique_ptr<Controller> directed = make_integral_action_controller(
      H, study::make_controller(prepared.problem(), bare), InputLimits{{-1.0}, {1.0}}, L_r);
  inner->reset();
  x_r = 0.0;
  int unwound = 0;
  for (int k = 0; k < 400; ++k) {
    const double a = 0.02 * (k % 100);
    const Eigen::Vector4d x(a, 0.0, a, 0.0);
    directed->sample(x, r, Ts, u, s);
    xa << x_r, x;
    inner->sample(xa, r, Ts, u_ref, s_ref);
    ASSERT_EQ(u(0), u_ref(0)) << "sample " << k;
    const double step = Ts * (r(0) - x(0));
    const double push = L_r(0, 0) * step;
    const bool deeper = (u(0) > 1.0 && push > 0.0) || (u(0) < -1.0 && push < 0.0);
    if (!deeper) {
      if (std::abs(u(0)) > 1.0) ++unwound;
      x_r += step;
    }
  }
  EXPECT_GT(unwound, 0) << "a saturated command whose integral step pulls it back integrates";
  EXPECT_THROW(
      (void)make_integral_action_controller(H, study::make_controller(prepared.problem(), bare),
                                            InputLimits{{-1.0, 0.0}, {}}),
      InvalidArgument);
}

TEST(IntegralAction, RefusesWhatItCannotDo) {
  // No tracked output to integrate.
  study::Problem none = link_step(true);
  none.tracked_outputs.clear();
  none.reference.reset();
  EXPECT_THROW(
      (void)study::PreparedProblem(load_plant("flexible_joint", {}, test::real_plugins()), none),
      DesignError);
  // A rate output has a zero at s = 0 from the torque: its integral cannot be held.
  LinearModel plant;
  plant.A = Eigen::Matrix2d{{0.0, 1.0}, {0.0, 0.0}};
  plant.B = Eigen::Vector2d(0.0, 1.0);
  plant.state_names = {"x", "v"};
  plant.input_names = {"f"};
  EXPECT_THAT(integral_action_refusal(plant, output_matrix(plant, {"v"})), HasSubstr("rank 2"));
  EXPECT_EQ(integral_action_refusal(plant, output_matrix(plant, {"x"})), "");
  // More outputs than inputs.
  EXPECT_THAT(integral_action_refusal(plant, output_matrix(plant, {"x", "v"})),
              HasSubstr("at least as many inputs"));
  // A state name that the integral would take.
  plant.state_names = {"x", "int_x"};
  EXPECT_THROW((void)integral_augmented(plant, {"x"}), InvalidArgument);
  // Designer options of the plant's size, not the augmented one's.
  study::Problem q = link_step(true);
  q.designer.parameters.set("Q", Eigen::MatrixXd(Eigen::MatrixXd::Identity(4, 4)));
  EXPECT_THROW(
      (void)study::PreparedProblem(load_plant("flexible_joint", {}, test::real_plugins()), q),
      ParameterError);
}

TEST(IntegralAction, UncertaintyIsLiftedOntoTheAugmentedModel) {
  UncertaintyBounds b;
  b.delta_A = Eigen::Matrix2d{{1.0, 2.0}, {3.0, 4.0}};
  b.delta_B = Eigen::Vector2d(5.0, 6.0);
  b.C = Eigen::Vector2d(7.0, 8.0);
  b.v_max = 0.5;
  const UncertaintyBounds a = integral_augmented(b, 1);
  ASSERT_EQ(a.delta_A->rows(), 3);
  EXPECT_TRUE(a.delta_A->bottomRightCorner(2, 2) == *b.delta_A);
  EXPECT_EQ(a.delta_A->row(0).norm() + a.delta_A->col(0).norm(), 0.0);
  EXPECT_TRUE(a.delta_B->bottomRows(2) == *b.delta_B);
  EXPECT_EQ((*a.delta_B)(0, 0), 0.0);
  EXPECT_TRUE(a.C->bottomRows(2) == *b.C);
  EXPECT_EQ(a.v_max, 0.5);
}

}  // namespace integral_action_test
}  // namespace
}  // namespace smc
