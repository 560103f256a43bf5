// Tests of the cart-pole plant plugin, loaded the way the framework loads it. The expected
// values come from mechanics worked out here (Jacobians by hand, conservation laws), not from
// the plugin's code or earlier output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <smc/core/linearize.h>
#include <smc/plugin_loader.h>

#include "plugins/plugin_test_util.h"
#include "support/reference.h"

namespace smc {
namespace {
namespace inverted_pendulum_test {

using Kind = PluginError::Kind;
using test::expect_invalid_argument;
using test::expect_plugin_error;

constexpr double kPi = std::numbers::pi;

LoadedPlant load(const ParameterSet& params = {}) {
  return load_plant_library(test::real_plugin("inverted_pendulum"), params);
}

ParameterSet with(const std::string& name, double value) {
  ParameterSet params;
  params.set(name, value);
  return params;
}

Eigen::VectorXd derivatives(const Plant& plant, const Eigen::VectorXd& x, double force) {
  Eigen::VectorXd dx(4);
  plant.derivatives(0.0, x, Eigen::VectorXd::Constant(1, force), dx);
  return dx;
}

Eigen::VectorXd state(double x, double x_dot, double theta, double theta_dot) {
  return Eigen::Vector4d(x, x_dot, theta, theta_dot);
}

// The physical constants of a configuration, as the test's own mechanics uses them.
struct Physics {
  double M = 1.0, m = 0.1, l = 0.5, g = 9.81, b = 0.1, c = 0.0, force_max = 10.0;

  double inertia() const { return 4.0 / 3.0 * m * l * l; }  // Uniform rod about its end.

  ParameterSet parameters() const {
    ParameterSet p;
    p.set("M", M);
    p.set("m", m);
    p.set("l", l);
    p.set("g", g);
    p.set("b", b);
    p.set("c", c);
    p.set("force_max", force_max);
    return p;
  }

  // E = (M + m) v^2 / 2 + m l cos(th) v w + I w^2 / 2 + m g l cos(th), x = [p, v, th, w].
  double energy(const Eigen::VectorXd& x) const {
    const double v = x(1);
    const double th = x(2);
    const double w = x(3);
    return 0.5 * (M + m) * v * v + m * l * std::cos(th) * v * w + 0.5 * inertia() * w * w +
           m * g * l * std::cos(th);
  }

  // Horizontal momentum of cart and rod: (M + m) v + m l cos(th) w.
  double momentum(const Eigen::VectorXd& x) const {
    return (M + m) * x(1) + m * l * std::cos(x(2)) * x(3);
  }

  // Upright linearization by hand. With s = sin th ~ th, cos th ~ 1, w^2 ~ 0 the Lagrange
  // equations are [M+m, m l; m l, I] [x_dd; th_dd] = [F - b v; m g l th - c w]; inverting the
  // mass matrix (determinant D0 = (M+m) I - (m l)^2) gives the rows below.
  Eigen::Matrix4d a_upright() const {
    const double ml = m * l;
    const double d0 = (M + m) * inertia() - ml * ml;
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    a(0, 1) = 1.0;
    a(1, 1) = -inertia() * b / d0;
    a(1, 2) = -ml * ml * g / d0;
    a(1, 3) = ml * c / d0;
    a(2, 3) = 1.0;
    a(3, 1) = ml * b / d0;
    a(3, 2) = (M + m) * m * g * l / d0;
    a(3, 3) = -(M + m) * c / d0;
    return a;
  }
  Eigen::Vector4d b_upright() const {
    const double ml = m * l;
    const double d0 = (M + m) * inertia() - ml * ml;
    return Eigen::Vector4d(0.0, inertia() / d0, 0.0, -ml / d0);
  }
};

void expect_matrix_near(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected,
                        double tolerance) {
  ASSERT_EQ(actual.rows(), expected.rows());
  ASSERT_EQ(actual.cols(), expected.cols());
  for (Eigen::Index i = 0; i < actual.rows(); ++i) {
    for (Eigen::Index j = 0; j < actual.cols(); ++j) {
      EXPECT_NEAR(actual(i, j), expected(i, j), tolerance) << "entry (" << i << ", " << j << ")";
    }
  }
}

TEST(InvertedPendulumTest, InfoNamesUnitsAndLimits) {
  const LoadedPlant loaded = load();
  const PlantInfo& info = loaded.info;
  EXPECT_EQ(info.name, "inverted_pendulum");
  EXPECT_EQ(info.version, "1.0.0");
  EXPECT_EQ(info.state_names, (std::vector<std::string>{"x", "x_dot", "theta", "theta_dot"}));
  EXPECT_EQ(info.state_units, (std::vector<std::string>{"m", "m/s", "rad", "rad/s"}));
  EXPECT_EQ(info.input_names, (std::vector<std::string>{"F"}));
  EXPECT_EQ(info.input_units, (std::vector<std::string>{"N"}));
  EXPECT_EQ(info.input_min, (std::vector<double>{-10.0}));
  EXPECT_EQ(info.input_max, (std::vector<double>{10.0}));
  EXPECT_EQ(loaded.plant->num_states(), 4);
  EXPECT_EQ(loaded.plant->num_inputs(), 1);
}

TEST(InvertedPendulumTest, ParametersHaveDefaultsUnitsAndDescriptions) {
  const LoadedPlant loaded = load();
  const ParameterSet& values = loaded.plant->parameter_values();
  EXPECT_EQ(values.scalar("M"), 1.0);
  EXPECT_EQ(values.scalar("m"), 0.1);
  EXPECT_EQ(values.scalar("l"), 0.5);
  EXPECT_EQ(values.scalar("g"), 9.81);
  EXPECT_EQ(values.scalar("b"), 0.1);
  EXPECT_EQ(values.scalar("c"), 0.0);
  EXPECT_EQ(values.scalar("force_max"), 10.0);
  const std::vector<ParameterSpec> specs = loaded.plant->parameters();
  EXPECT_EQ(specs.size(), 7u);
  test::expect_documented_scalars(specs);
}

TEST(InvertedPendulumTest, ListedWithItsDimensions) {
  const auto listings = list_plugins(PluginSearchPath{{test::real_plugin_dir()}});
  auto it = std::find_if(listings.begin(), listings.end(), [](const PluginListing& l) {
    return l.path.stem() == "inverted_pendulum";
  });
  ASSERT_NE(it, listings.end());
  ASSERT_TRUE(it->info.has_value()) << it->error;
  EXPECT_EQ(it->states, 4);
  EXPECT_EQ(it->inputs, 1);
}

TEST(InvertedPendulumTest, UprightIsAnEquilibriumAndTheOperatingPoint) {
  const LoadedPlant loaded = load();
  const OperatingPoint op = loaded.plant->operating_point();
  EXPECT_EQ(op.x, Eigen::VectorXd::Zero(4));
  EXPECT_EQ(op.u, Eigen::VectorXd::Zero(1));
  EXPECT_EQ(derivatives(*loaded.plant, Eigen::VectorXd::Zero(4), 0.0), Eigen::VectorXd::Zero(4));
  // The cart position does not matter.
  EXPECT_EQ(derivatives(*loaded.plant, state(3.0, 0.0, 0.0, 0.0), 0.0), Eigen::VectorXd::Zero(4));
}

TEST(InvertedPendulumTest, DefaultLinearModelIsTheUprightJacobian) {
  const Physics physics;
  const LoadedPlant loaded = load();
  const LinearModel model = loaded.plant->linear_model();
  expect_matrix_near(model.A, physics.a_upright(), 1e-8);
  expect_matrix_near(model.B, physics.b_upright(), 1e-8);
  EXPECT_EQ(model.state_names, loaded.info.state_names);
  EXPECT_EQ(model.input_names, loaded.info.input_names);
  // Rough magnitudes as a sanity check of the hand derivation: theta_dd / theta ~ 15.8 1/s^2.
  EXPECT_NEAR(model.A(3, 2), 15.79, 0.01);
  EXPECT_NEAR(model.B(1, 0), 0.9756, 1e-4);
}

TEST(InvertedPendulumTest, LinearModelFollowsTheParameters) {
  Physics physics;
  physics.M = 2.5;
  physics.m = 0.4;
  physics.l = 0.8;
  physics.g = 9.0;
  physics.b = 0.7;
  physics.c = 0.05;
  physics.force_max = 3.0;
  const LinearModel model = load(physics.parameters()).plant->linear_model();
  expect_matrix_near(model.A, physics.a_upright(), 1e-8);
  expect_matrix_near(model.B, physics.b_upright(), 1e-8);
}

TEST(InvertedPendulumTest, UprightIsUnstableAndHangingIsStable) {
  const LoadedPlant loaded = load();
  const Eigen::VectorXcd upright = smc::test::ref::eigenvalues(loaded.plant->linear_model().A);
  EXPECT_GT(upright.real().maxCoeff(), 1.0);  // The pole falls over.

  const Eigen::VectorXd hanging = state(0.0, 0.0, kPi, 0.0);
  EXPECT_LT(derivatives(*loaded.plant, hanging, 0.0).cwiseAbs().maxCoeff(), 1e-14);
  const LinearModel model = linearize(*loaded.plant, hanging, Eigen::VectorXd::Zero(1));
  const Eigen::VectorXcd eig = smc::test::ref::eigenvalues(model.A);
  EXPECT_LE(eig.real().maxCoeff(), 1e-9) << eig.transpose();
  // The pole swings about the bottom: a lightly damped oscillatory pair.
  EXPECT_GT(eig.imag().maxCoeff(), 1.0) << eig.transpose();
}

// dE/dt along f equals the power of the external and friction forces, and the horizontal
// momentum changes by the horizontal forces: F_a v - b v^2 - c w^2 and F_a - b v. Together
// these two laws fix both accelerations, at any state, with friction and the force limit.
TEST(InvertedPendulumTest, EnergyAndMomentumBalanceAtArbitraryStates) {
  Physics physics;
  physics.b = 0.3;
  physics.c = 0.02;
  const LoadedPlant loaded = load(physics.parameters());
  const double inertia = physics.inertia();
  const double ml = physics.m * physics.l;
  const Eigen::VectorXd states[] = {state(0.2, 0.5, 0.3, -1.0), state(-1.0, -2.0, 2.0, 3.0),
                                    state(0.0, 1.5, -2.8, 0.4), state(0.7, 0.0, 1.2, 6.0)};
  for (const Eigen::VectorXd& x : states) {
    for (const double force : {0.0, 4.0, -7.5, 25.0}) {
      const Eigen::VectorXd f = derivatives(*loaded.plant, x, force);
      const double v = x(1);
      const double th = x(2);
      const double w = x(3);
      const double acting = std::clamp(force, -physics.force_max, physics.force_max);
      EXPECT_EQ(f(0), v);
      EXPECT_EQ(f(2), w);
      // Gradient of E with respect to (v, th, w).
      const double de_dv = (physics.M + physics.m) * v + ml * std::cos(th) * w;
      const double de_dth = -ml * std::sin(th) * v * w - ml * physics.g * std::sin(th);
      const double de_dw = ml * std::cos(th) * v + inertia * w;
      const double power = de_dv * f(1) + de_dth * w + de_dw * f(3);
      const double scale = 1.0 + std::abs(acting * v) + physics.b * v * v;
      EXPECT_NEAR(power, acting * v - physics.b * v * v - physics.c * w * w, 1e-12 * scale)
          << "x = " << x.transpose() << ", F = " << force;
      // d/dt [(M + m) v + m l cos(th) w].
      const double momentum_rate =
          (physics.M + physics.m) * f(1) + ml * std::cos(th) * f(3) - ml * std::sin(th) * w * w;
      EXPECT_NEAR(momentum_rate, acting - physics.b * v, 1e-12 * scale)
          << "x = " << x.transpose() << ", F = " << force;
    }
  }
}

TEST(InvertedPendulumTest, EnergyIsConservedWithoutFrictionOrForce) {
  Physics physics;
  physics.b = 0.0;
  physics.c = 0.0;
  const LoadedPlant loaded = load(physics.parameters());
  const Plant& plant = *loaded.plant;
  const auto f = [&](const Eigen::VectorXd& x) { return derivatives(plant, x, 0.0); };
  Eigen::VectorXd x = state(0.0, 0.0, 0.3, 0.0);
  const double e0 = physics.energy(x);
  const double p0 = physics.momentum(x);
  const double h = 1e-3;
  double max_drift = 0.0;
  double max_angle = 0.0;
  for (int step = 0; step < 3000; ++step) {  // Classical RK4 over 3 s.
    const Eigen::VectorXd k1 = f(x);
    const Eigen::VectorXd k2 = f(x + 0.5 * h * k1);
    const Eigen::VectorXd k3 = f(x + 0.5 * h * k2);
    const Eigen::VectorXd k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    max_drift = std::max(max_drift, std::abs(physics.energy(x) - e0) / std::abs(e0));
    max_angle = std::max(max_angle, std::abs(x(2)));
    EXPECT_NEAR(physics.momentum(x), p0, 1e-8);
  }
  EXPECT_GT(max_angle, kPi);  // The pole really fell through the bottom.
  EXPECT_LE(max_drift, 1e-8);
}

TEST(InvertedPendulumTest, ForceIsClampedAtForceMax) {
  const LoadedPlant loaded = load();
  const Plant& plant = *loaded.plant;
  const Eigen::VectorXd x = state(0.1, -0.2, 0.15, 0.3);
  EXPECT_EQ(derivatives(plant, x, 1000.0), derivatives(plant, x, 10.0));
  EXPECT_EQ(derivatives(plant, x, -1000.0), derivatives(plant, x, -10.0));
  EXPECT_NE(derivatives(plant, x, 5.0), derivatives(plant, x, 10.0));  // Inside: not clamped.
  Eigen::VectorXd actual(1);
  plant.actual_inputs(x, Eigen::VectorXd::Constant(1, 1000.0), actual);
  EXPECT_EQ(actual(0), 10.0);
  plant.actual_inputs(x, Eigen::VectorXd::Constant(1, -3.0), actual);
  EXPECT_EQ(actual(0), -3.0);

  const LoadedPlant tight = load(with("force_max", 2.0));
  EXPECT_EQ(tight.info.input_min, (std::vector<double>{-2.0}));
  EXPECT_EQ(tight.info.input_max, (std::vector<double>{2.0}));
  EXPECT_EQ(derivatives(*tight.plant, x, 1000.0), derivatives(*tight.plant, x, 2.0));
  EXPECT_EQ(derivatives(*tight.plant, x, 2.0), derivatives(plant, x, 2.0));
  tight.plant->actual_inputs(x, Eigen::VectorXd::Constant(1, -5.0), actual);
  EXPECT_EQ(actual(0), -2.0);
}

TEST(InvertedPendulumTest, EachBadParameterIsRefusedClearly) {
  expect_plugin_error([] { load(with("M", 0.0)); }, Kind::kFactoryThrew,
                      {"inverted_pendulum", "M = 0 kg", "cart mass must be > 0", "give M > 0"});
  expect_plugin_error([] { load(with("M", -1.0)); }, Kind::kFactoryThrew,
                      {"M = -1 kg", "give M > 0"});
  expect_plugin_error([] { load(with("m", 0.0)); }, Kind::kFactoryThrew,
                      {"m = 0 kg", "pendulum mass must be > 0", "give m > 0"});
  expect_plugin_error([] { load(with("l", -0.5)); }, Kind::kFactoryThrew,
                      {"l = -0.5 m", "length must be > 0", "give l > 0"});
  expect_plugin_error([] { load(with("g", 0.0)); }, Kind::kFactoryThrew,
                      {"g = 0 m/s^2", "gravitational acceleration", "give g > 0"});
  expect_plugin_error([] { load(with("b", -0.1)); }, Kind::kFactoryThrew,
                      {"b = -0.1 N s/m", "cart friction", "must be >= 0", "give b >= 0"});
  expect_plugin_error([] { load(with("c", -0.01)); }, Kind::kFactoryThrew,
                      {"c = -0.01 N m s/rad", "pivot friction", "must be >= 0", "give c >= 0"});
  expect_plugin_error([] { load(with("force_max", 0.0)); }, Kind::kFactoryThrew,
                      {"force_max = 0 N", "force limit", "give force_max > 0"});
  expect_invalid_argument([] { load(with("mass", 1.0)); }, {"has no parameter 'mass'"});
}

TEST(InvertedPendulumTest, RefusedConfigurationChangesNothing) {
  const LoadedPlant loaded = load(with("force_max", 3.0));
  ParameterSet bad;
  bad.set("force_max", 5.0);
  bad.set("l", 0.0);
  expect_invalid_argument([&] { loaded.plant->configure(bad); }, {"l = 0 m"});
  // The limit of the refused configuration was not taken over.
  EXPECT_EQ(loaded.plant->info().input_max, (std::vector<double>{3.0}));
  loaded.plant->configure(with("force_max", 4.0));
  EXPECT_EQ(loaded.plant->info().input_max, (std::vector<double>{4.0}));
}

}  // namespace inverted_pendulum_test
}  // namespace
}  // namespace smc
