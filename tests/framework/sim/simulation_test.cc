// The simulator against closed forms: RK4 order, zero-order hold against the exact
// discretization, the reaching time of an ideal sliding mode, divergence and plant failures.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/controller.h>
#include <smc/core/design.h>
#include <smc/core/integrator.h>
#include <smc/core/simulation.h>
#include <smc/designers/pole_placement.h>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "../../support/expect.h"
#include "support/reference.h"
#include "test_plants.h"

namespace smc {
namespace {
namespace simulation_test {

using test::LinearTestPlant;
using ::testing::HasSubstr;

// The inline size checks of the per-step plant calls name the call, the sizes it wants and
// the sizes it got.
TEST(PlantCalls, WrongSizesAndAnUnconfiguredPlantAreRefusedByName) {
  LinearTestPlant plant(Eigen::Matrix2d::Identity(), Eigen::Vector2d(0.0, 1.0));
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(2), u = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd dx(2), actual(1), wrong(3);
  EXPECT_THAT(test::message_of([&] { plant.derivatives(0.0, x, u, dx); }),
              HasSubstr("not configured"));
  plant.configure({});
  EXPECT_EQ(test::message_of([&] { plant.derivatives(0.0, x, u, dx); }), "(no exception)");
  EXPECT_EQ(test::message_of([&] { plant.derivatives(0.0, x, u, wrong); }),
            "derivatives() wants x of size 2, u of size 1 and dx of size 2; got 2, 1 and 3");
  EXPECT_EQ(test::message_of([&] { plant.actual_inputs(wrong, u, actual); }),
            "actual_inputs() wants x of size 2, u of size 1 and actual of size 1; got 3, 1 and 1");
}

// u = K x (a fixed-gain controller with no nonlinear term).
std::unique_ptr<Controller> state_feedback(const Eigen::MatrixXd& K) {
  FixedGains g;
  g.L = K;
  g.M = Eigen::MatrixXd::Zero(1, K.cols());
  g.N = Eigen::MatrixXd::Zero(K.rows(), K.cols());
  g.F = Eigen::MatrixXd::Zero(K.rows(), 0);
  return make_fixed_gain_controller(g, make_no_smoothing(), NonlinearOn::kState);
}

Eigen::VectorXd final_state(const SimulationResult& r, Eigen::Index n) {
  return r.trajectory.data.row(r.trajectory.data.rows() - 1).segment(1, n).transpose();
}

TEST(Simulation, Rk4GlobalErrorDropsSixteenfoldWhenTheStepIsHalved) {
  // Harmonic oscillator x1' = x2, x2' = -x1: x(t) = (cos t, -sin t) from (1, 0).
  Eigen::Matrix2d A;
  A << 0, 1, -1, 0;
  LinearTestPlant plant(A, Eigen::Vector2d::Zero());
  plant.configure({});
  const auto error_with = [&](double dt) {
    auto controller = state_feedback(Eigen::RowVector2d::Zero());
    SimulationOptions o;
    o.t_final = 2.0;
    o.dt = dt;
    o.x0 = Eigen::Vector2d(1.0, 0.0);
    const SimulationResult r = simulate(plant, *controller, {}, o);
    EXPECT_TRUE(r.completed());
    return (final_state(r, 2) - Eigen::Vector2d(std::cos(2.0), -std::sin(2.0))).norm();
  };
  const double e1 = error_with(0.1);
  const double e2 = error_with(0.05);
  const double e3 = error_with(0.025);
  EXPECT_NEAR(e1 / e2, 16.0, 1.0);
  EXPECT_NEAR(e2 / e3, 16.0, 1.0);
}

// A plant's own RK4 step is taken at every RK4 step and nowhere else: the same run as through
// its derivatives (to rounding), none under Dopri5 or when the plant declines.
TEST(Simulation, TheRk4IntegratorTakesThePlantsOwnStepWhenOffered) {
  const auto fly = [](const Plant& plant, const std::string& integrator) {
    auto controller = state_feedback(Eigen::RowVector2d(-1.0, -2.0));
    SimulationOptions o;
    o.t_final = 2.0;
    o.dt = 0.01;
    o.integrator = integrator;
    o.x0 = Eigen::Vector2d(1.0, -0.5);
    const SimulationResult r = simulate(plant, *controller, {}, o);
    EXPECT_TRUE(r.completed()) << r.message;
    return r.trajectory.data;
  };
  test::SelfSteppingPlant own, declining(true), under_dopri;
  for (Plant* p : std::initializer_list<Plant*>{&own, &declining, &under_dopri}) p->configure({});
  const Eigen::MatrixXd stepped = fly(own, "rk4");
  EXPECT_EQ(own.own_steps(), 200);
  const Eigen::MatrixXd through = fly(declining, "rk4");
  EXPECT_EQ(declining.own_steps(), 0);
  ASSERT_EQ(stepped.rows(), through.rows());
  EXPECT_LE((stepped - through).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_GT(stepped.col(1).cwiseAbs().maxCoeff(), 0.5);  // It flew.
  (void)fly(under_dopri, "dopri5");
  EXPECT_EQ(under_dopri.own_steps(), 0);
}

// SMC_PLANT_RK4_STEP steps a plant of the sizes it names and declines, leaving x alone, when
// the plant is configured to others.
TEST(Simulation, APlantsOwnStepDeclinesForOtherSizes) {
  test::ResizablePlant two, three;
  two.configure({});
  ParameterSet p;
  p.set("states", 3.0);
  three.configure(p);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.5);
  Eigen::VectorXd x2 = Eigen::Vector2d(1.0, -1.0);
  EXPECT_TRUE(two.rk4_step(0.0, 0.1, u, x2));
  EXPECT_NE(x2, Eigen::Vector2d(1.0, -1.0));
  Eigen::VectorXd x3 = Eigen::Vector3d(1.0, -1.0, 2.0);
  EXPECT_FALSE(three.rk4_step(0.0, 0.1, u, x3));
  EXPECT_EQ(x3, Eigen::Vector3d(1.0, -1.0, 2.0));
}

// The generic RK4 (a plant without a step of its own, here of 1, 3, 8 and 13 states: a size
// fixed at compile time, odd and even, and the run-time one) is classic RK4 over
// derivatives(), to the bit: its stages read back entry by entry give the same sums.
TEST(Simulation, TheGenericRk4IsClassicRk4ToTheBit) {
  for (const int n : {1, 3, 8, 13}) {
    SCOPED_TRACE(n);
    test::ResizablePlant plant;
    ParameterSet p;
    p.set("states", static_cast<double>(n));
    plant.configure(p);
    const double t0 = 0.25, t1 = 0.35, h = t1 - t0, hh = 0.5 * h;
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.75);
    Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    Eigen::VectorXd expected = x, k1(n), k2(n), k3(n), k4(n), tmp(n);
    plant.derivatives(t0, expected, u, k1);
    for (int i = 0; i < n; ++i) tmp(i) = expected(i) + hh * k1(i);
    plant.derivatives(t0 + hh, tmp, u, k2);
    for (int i = 0; i < n; ++i) tmp(i) = expected(i) + hh * k2(i);
    plant.derivatives(t0 + hh, tmp, u, k3);
    for (int i = 0; i < n; ++i) tmp(i) = expected(i) + h * k3(i);
    plant.derivatives(t1, tmp, u, k4);
    for (int i = 0; i < n; ++i) {
      expected(i) += (h / 6.0) * (k1(i) + 2.0 * k2(i) + 2.0 * k3(i) + k4(i));
    }
    const auto rk4 = find_component(integrators(), "rk4", "integrator").build({}, n, h);
    rk4->advance(plant, t0, t1, u, x);
    for (int i = 0; i < n; ++i) EXPECT_EQ(x(i), expected(i)) << "entry " << i;
  }
}

TEST(Simulation, ZeroOrderHoldMatchesTheExactDiscretization) {
  // A lightly damped 3-state plant under u_k = K x_k held for Ts; exact: x_{k+1} = (Φ + Γ K) x_k
  // with [Φ Γ; 0 I] = exp([A B; 0 0] Ts).
  Eigen::Matrix3d A;
  A << 0, 1, 0, -2, -0.3, 1, 0, 0, -4;
  const Eigen::Vector3d B(0, 0, 4);
  const Eigen::RowVector3d K(-1.0, -0.5, -0.2);
  const double Ts = 0.05;
  Eigen::Matrix4d Z = Eigen::Matrix4d::Zero();
  Z.topLeftCorner<3, 3>() = A * Ts;
  Z.topRightCorner<3, 1>() = B * Ts;
  const Eigen::Matrix4d E = Z.exp();
  const Eigen::Matrix3d step = E.topLeftCorner<3, 3>() + E.topRightCorner<3, 1>() * K;
  const Eigen::Vector3d x0(1.0, -0.5, 0.25);
  Eigen::Vector3d exact = x0;
  const int samples = 40;
  for (int k = 0; k < samples; ++k) exact = step * exact;

  LinearTestPlant plant(A, B);
  plant.configure({});
  auto controller = state_feedback(K);
  SimulationOptions o;
  o.dt = Ts / 50.0;
  o.control_period = Ts;
  o.t_final = samples * Ts;
  o.x0 = x0;
  const SimulationResult r = simulate(plant, *controller, {}, o);
  ASSERT_TRUE(r.completed());
  EXPECT_LT((final_state(r, 3) - exact).cwiseAbs().maxCoeff(), 1e-10);
  // The held input is piecewise constant: within one period it does not change.
  const auto& data = r.trajectory.data;
  EXPECT_EQ(data(1, 4), data(49, 4));
  EXPECT_NE(data(49, 4), data(50, 4));
}

TEST(Simulation, ReachingTimeOfAnIdealSlidingModeOnADoubleIntegratorMatchesTheClosedForm) {
  // x1' = x2, x2' = u. With s = G x and the constant-rate law s' = -k sgn s the sliding
  // variable falls linearly: |s(t)| = |s(0)| - k t, so |s| <= ε from t = (|s(0)| - ε) / k.
  Eigen::Matrix2d A;
  A << 0, 1, 0, 0;
  const Eigen::Vector2d B(0, 1);
  LinearModel model;
  model.A = A;
  model.B = B;
  model.state_names = {"x1", "x2"};
  model.input_names = {"u"};
  const PolePlacementDesigner designer(Eigen::VectorXcd::Constant(1, -2.0));
  const Design d = design_controller(
      model, designer, *make_constant_rate_reaching(Eigen::VectorXd::Constant(1, 1.0)), {});
  SlidingModeGains g;
  g.L = d.L;
  g.G = d.surface.G;
  g.W = smc::test::ref::inverse(Eigen::MatrixXd(g.G * B));
  g.F = Eigen::MatrixXd::Zero(1, 0);
  const double k = 1.5;
  auto controller =
      make_sliding_mode_controller(g, make_constant_rate_reaching(Eigen::VectorXd::Constant(1, k)),
                                   make_no_smoothing(), NonlinearOn::kState);
  LinearTestPlant plant(A, B);
  plant.configure({});
  SimulationOptions o;
  o.dt = 1e-4;
  o.t_final = 4.0;
  o.x0 = Eigen::Vector2d(1.0, 0.5);
  const double s0 = std::abs((g.G * o.x0)(0));
  MetricOptions mo;
  mo.reaching_epsilon = 0.01 * s0;
  const SimulationResult r = simulate(plant, *controller, {}, o, mo);
  ASSERT_TRUE(r.completed());
  ASSERT_TRUE(r.metrics.reaching_time.has_value());
  EXPECT_NEAR(*r.metrics.reaching_time, (s0 - mo.reaching_epsilon) / k, 2 * o.dt);
  // On the surface the state decays with the sliding pole: x1(4) ≈ x1(t_r) e^{-2 (4 - t_r)}.
  EXPECT_LT(std::abs(final_state(r, 2)(0)), 5e-2);
}

TEST(Simulation, DivergenceIsAResultWithItsTime) {
  // x' = x from 1: crosses 1e6 at t = ln 1e6 = 13.8 s.
  LinearTestPlant plant(Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Zero(1, 1));
  plant.configure({});
  auto controller = state_feedback(Eigen::MatrixXd::Zero(1, 1));
  SimulationOptions o;
  o.t_final = 20.0;
  o.dt = 1e-3;
  o.x0 = Eigen::VectorXd::Ones(1);
  const SimulationResult r = simulate(plant, *controller, {}, o);
  EXPECT_FALSE(r.completed());
  EXPECT_EQ(r.outcome, Outcome::kDiverged);
  EXPECT_NEAR(r.t_end, std::log(1e6), 2e-3);
  EXPECT_THAT(r.message, HasSubstr("state 'x1' left +-1e+06"));
  // Every logged row is finite.
  EXPECT_TRUE(r.trajectory.data.allFinite());
}

TEST(Simulation, APlantThatThrowsEndsTheRunWithItsMessageAndTime) {
  test::FailingPlant plant(0.5);
  plant.configure({});
  auto controller = state_feedback(Eigen::MatrixXd::Constant(1, 1, -1.0));
  SimulationOptions o;
  o.t_final = 1.0;
  o.dt = 0.01;
  o.x0 = Eigen::VectorXd::Ones(1);
  const SimulationResult r = simulate(plant, *controller, {}, o);
  EXPECT_EQ(r.outcome, Outcome::kPlantError);
  EXPECT_NEAR(r.t_end, 0.5, 0.011);
  EXPECT_THAT(r.message, HasSubstr("the model left its table at x = 3.5"));
  EXPECT_THAT(r.message, HasSubstr("plant 'failing' failed at t = 0.5"));
}

TEST(Simulation, Dopri5LandsOnTheSampleInstantsAndMatchesTheExactSolution) {
  Eigen::Matrix2d A;
  A << 0, 1, -1, 0;
  LinearTestPlant plant(A, Eigen::Vector2d::Zero());
  plant.configure({});
  auto controller = state_feedback(Eigen::RowVector2d::Zero());
  SimulationOptions o;
  o.t_final = 3.0;
  o.dt = 0.1;
  o.integrator = "dopri5";
  o.integrator_parameters.set("rtol", 1e-10);
  o.integrator_parameters.set("atol", 1e-12);
  o.x0 = Eigen::Vector2d(1.0, 0.0);
  const SimulationResult r = simulate(plant, *controller, {}, o);
  ASSERT_TRUE(r.completed());
  const auto& data = r.trajectory.data;
  ASSERT_EQ(data.rows(), 31);
  for (Eigen::Index i = 0; i < data.rows(); ++i) {
    const double t = data(i, 0);
    EXPECT_DOUBLE_EQ(t, 0.1 * static_cast<double>(i));
    EXPECT_NEAR(data(i, 1), std::cos(t), 1e-8);
    EXPECT_NEAR(data(i, 2), -std::sin(t), 1e-8);
  }
}

TEST(Simulation, TrackingMetricsOfAKnownSignal) {
  // x' = 0 from x = 0 tracking r = t: e = -t, max 2, IAE = 2, ISE = 8/3 over [0, 2].
  LinearTestPlant plant(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1));
  plant.configure({});
  FixedGains g;
  g.L = g.N = Eigen::MatrixXd::Zero(1, 1);
  g.M = Eigen::MatrixXd::Zero(1, 1);
  g.F = Eigen::MatrixXd::Zero(1, 1);
  auto controller = make_fixed_gain_controller(g, make_no_smoothing(), NonlinearOn::kState);
  SimulationOptions o;
  o.t_final = 2.0;
  o.dt = 1e-3;
  const SimulationResult r =
      simulate(plant, *controller, {{0, make_ramp_hold_reference(1.0, 10.0)}}, o);
  ASSERT_EQ(r.metrics.tracking.size(), 1u);
  EXPECT_NEAR(r.metrics.tracking[0].max_abs, 2.0, 1e-12);
  EXPECT_NEAR(r.metrics.tracking[0].iae, 2.0, 1e-9);
  EXPECT_NEAR(r.metrics.tracking[0].ise, 8.0 / 3.0, 1e-6);  // Trapezoid error dt²/3 · ... ≈ 7e-7.
  EXPECT_NEAR(r.metrics.tracking[0].max_abs_final, 2.0, 1e-12);
  EXPECT_EQ(r.trajectory.columns.back(), "actual_u1");
  EXPECT_EQ(r.trajectory.columns[4], "ref_x1");
}

TEST(Simulation, OutputEveryDecimatesTheLogButNotTheMetrics) {
  LinearTestPlant plant(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1));
  plant.configure({});
  SimulationOptions o;
  o.t_final = 1.0;
  o.dt = 1e-3;
  o.output_every = 300;  // 0, 0.3, 0.6, 0.9 and the last instant 1.0.
  FixedGains g;
  g.L = g.M = g.N = g.F = Eigen::MatrixXd::Zero(1, 1);
  auto tracking = make_fixed_gain_controller(g, make_no_smoothing(), NonlinearOn::kState);
  const SimulationResult r =
      simulate(plant, *tracking, {{0, make_ramp_hold_reference(1.0, 10.0)}}, o);
  ASSERT_EQ(r.trajectory.data.rows(), 5);
  EXPECT_DOUBLE_EQ(r.trajectory.data(3, 0), 0.9);
  EXPECT_DOUBLE_EQ(r.trajectory.data(4, 0), 1.0);
  EXPECT_NEAR(r.metrics.tracking[0].iae, 0.5, 1e-12);  // Still every step: ∫ t dt over [0, 1].
}

TEST(References, ValuesMatchTheirDefinitions) {
  const auto step = make_step_reference(2.0, 1.0);
  EXPECT_EQ(step->value(0.999), 0.0);
  EXPECT_EQ(step->value(1.0), 2.0);
  const auto ramp = make_ramp_hold_reference(50.0, 4.0);
  EXPECT_DOUBLE_EQ(ramp->value(2.0), 100.0);
  EXPECT_DOUBLE_EQ(ramp->value(9.0), 200.0);
  const auto sine = make_sine_reference(3.0, 0.5, 0.25, 1.0);
  EXPECT_NEAR(sine->value(0.7), 1.0 + 3.0 * std::sin(M_PI * 0.7 + 0.25), 1e-15);
  const auto table = make_table_reference({0.0, 2.0, 5.0}, {0.0, 100.0, 40.0});
  EXPECT_DOUBLE_EQ(table->value(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(table->value(1.0), 50.0);
  EXPECT_DOUBLE_EQ(table->value(3.5), 70.0);
  EXPECT_DOUBLE_EQ(table->value(9.0), 40.0);
  EXPECT_THAT(test::message_of([] {
                make_table_reference({0.0, 2.0, 2.0}, {1, 2, 3});
              }),
              HasSubstr("table.times: must increase strictly"));
  EXPECT_THAT(test::message_of([] {
                make_table_reference({0.0, 1.0}, {1.0});
              }),
              HasSubstr("2 times but 1 values"));
}

TEST(Simulation, BadOptionsAreRefusedNamingTheOption) {
  LinearTestPlant plant(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1));
  plant.configure({});
  auto controller = state_feedback(Eigen::MatrixXd::Zero(1, 1));
  const auto refused = [&](const SimulationOptions& o) {
    return test::message_of([&] { Simulation sim(plant, *controller, {}, o); });
  };
  SimulationOptions o;
  o.dt = 0.0;
  EXPECT_THAT(refused(o), HasSubstr("simulation.dt: must be > 0"));
  o = {};
  o.dt = -1e-3;
  EXPECT_THAT(refused(o), HasSubstr("simulation.dt: must be > 0"));
  o = {};
  o.control_period = 5e-4;
  EXPECT_THAT(refused(o),
              HasSubstr("simulation.control_period: 0.0005 is smaller than dt = 0.001"));
  o = {};
  o.control_period = 2.5e-3;
  EXPECT_THAT(refused(o), HasSubstr("is not a multiple of dt"));
  // A ratio beyond any step count (the config fuzz's find: UBSan saw inf cast to long long).
  o = {};
  o.control_period = 1e300;
  o.dt = 1e-10;
  o.t_final = 1e-3;
  EXPECT_THAT(refused(o), HasSubstr("is not a multiple of dt"));
  o = {};
  o.t_final = 1.0005;
  EXPECT_THAT(refused(o), HasSubstr("make t_final a multiple of dt"));
  o = {};
  o.t_final = 1e308;  // One step of 1e308 s: the error integrals would overflow.
  o.dt = 1e308;
  EXPECT_THAT(refused(o), HasSubstr("simulation.t_final: 1e+308 is above 1e+100"));
  o = {};
  o.x0 = Eigen::Vector2d::Zero();
  EXPECT_THAT(refused(o), HasSubstr("2 entries for a plant of 1 state"));
  o = {};
  o.output_every = 0;
  EXPECT_THAT(refused(o), HasSubstr("simulation.output_every: must be >= 1"));
}

}  // namespace simulation_test
}  // namespace
}  // namespace smc
