// Tests of the magnetic levitation plant plugin, loaded the way the framework loads it. The
// expected values are closed forms worked out here (the equilibrium current, the Jacobian, the
// poles), and central differences of the plugin's derivatives, not the plugin's own numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <smc/core/linearize.h>
#include <smc/plant_check.h>
#include <smc/plugin_loader.h>
#include <smc/testing/plant_test.h>

#include "plugins/plugin_test_util.h"
#include "support/reference.h"

namespace smc {
namespace {
namespace maglev_test {

using Kind = PluginError::Kind;
using test::expect_invalid_argument;
using test::expect_plugin_error;

LoadedPlant load(const ParameterSet& params = {}) {
  return load_plant_library(test::real_plugin("maglev"), params);
}

ParameterSet with(const std::string& name, double value) {
  ParameterSet params;
  params.set(name, value);
  return params;
}

Eigen::VectorXd derivatives(const Plant& plant, double gap, double velocity, double current) {
  Eigen::VectorXd dx(2);
  plant.derivatives(0.0, Eigen::Vector2d(gap, velocity), Eigen::VectorXd::Constant(1, current), dx);
  return dx;
}

// The physical constants of a configuration, as the test's own closed forms use them.
struct Physics {
  double mass = 0.068, k = 3.27e-5, g = 9.81, damping = 0.0, current_max = 3.0, gap_min = 0.001,
         gap_op = 0.008;

  ParameterSet parameters() const {
    ParameterSet p;
    p.set("mass", mass);
    p.set("k", k);
    p.set("g", g);
    p.set("damping", damping);
    p.set("current_max", current_max);
    p.set("gap_min", gap_min);
    p.set("gap_op", gap_op);
    return p;
  }

  // The force balance k (i / x)^2 = m g solved for i.
  double current_at(double gap) const { return gap * std::sqrt(mass * g / k); }

  // dv/dt by hand, with the current clamped and the gap floored at the magnet face.
  double acceleration(double gap, double velocity, double current) const {
    const double i = std::clamp(current, 0.0, current_max);
    const double x = std::max(gap, gap_min);
    return g - k * i * i / (x * x) / mass - damping / mass * velocity;
  }

  // The Jacobian at (gap_op, 0, i*) by hand: d/dx of -k i^2 x^-2 / m is 2 k i^2 / (m x^3),
  // d/di is -2 k i / (m x^2).
  Eigen::Matrix2d a_op() const {
    const double x = gap_op;
    const double i = current_at(x);
    Eigen::Matrix2d a;
    a << 0.0, 1.0, 2.0 * k * i * i / (mass * x * x * x), -damping / mass;
    return a;
  }
  Eigen::Vector2d b_op() const {
    const double x = gap_op;
    return Eigen::Vector2d(0.0, -2.0 * k * current_at(x) / (mass * x * x));
  }
};

void expect_relative(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected,
                     double tolerance) {
  ASSERT_EQ(actual.rows(), expected.rows());
  ASSERT_EQ(actual.cols(), expected.cols());
  for (Eigen::Index i = 0; i < actual.rows(); ++i) {
    for (Eigen::Index j = 0; j < actual.cols(); ++j) {
      EXPECT_NEAR(actual(i, j), expected(i, j), tolerance * std::max(1.0, std::abs(expected(i, j))))
          << "entry (" << i << ", " << j << ")";
    }
  }
}

// [A B] by central differences of the plugin's derivatives with relative steps of 1e-5 (the
// third derivative of x^-2 makes the error ~ 2 (1e-5)^2 relative).
Eigen::MatrixXd central_differences(const Plant& plant, const OperatingPoint& op) {
  Eigen::MatrixXd jacobian(2, 3);
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d z(op.x(0), op.x(1), op.u(0));
    const double h = 1e-5 * std::max(std::abs(z(j)), j == 1 ? 1.0 : 0.0);
    Eigen::Vector3d zp = z;
    Eigen::Vector3d zm = z;
    zp(j) += h;
    zm(j) -= h;
    jacobian.col(j) =
        (derivatives(plant, zp(0), zp(1), zp(2)) - derivatives(plant, zm(0), zm(1), zm(2))) /
        (2.0 * h);
  }
  return jacobian;
}

TEST(MaglevTest, InfoNamesUnitsAndLimits) {
  const LoadedPlant loaded = load();
  const PlantInfo& info = loaded.info;
  EXPECT_EQ(info.name, "maglev");
  EXPECT_EQ(info.version, "1.0.0");
  EXPECT_FALSE(info.description.empty());
  EXPECT_EQ(info.description.find('\n'), std::string::npos);
  EXPECT_EQ(info.state_names, (std::vector<std::string>{"gap", "velocity"}));
  EXPECT_EQ(info.state_units, (std::vector<std::string>{"m", "m/s"}));
  EXPECT_EQ(info.input_names, (std::vector<std::string>{"current"}));
  EXPECT_EQ(info.input_units, (std::vector<std::string>{"A"}));
  EXPECT_EQ(info.input_min, (std::vector<double>{0.0}));
  EXPECT_EQ(info.input_max, (std::vector<double>{3.0}));
  EXPECT_TRUE(info.linear_model_is_jacobian);
  EXPECT_EQ(load(with("current_max", 5.0)).info.input_max, (std::vector<double>{5.0}));
}

TEST(MaglevTest, ParametersHaveDefaultsUnitsAndDescriptions) {
  const LoadedPlant loaded = load();
  const ParameterSet& values = loaded.plant->parameter_values();
  EXPECT_EQ(values.scalar("mass"), 0.068);
  EXPECT_EQ(values.scalar("k"), 3.27e-5);
  EXPECT_EQ(values.scalar("g"), 9.81);
  EXPECT_EQ(values.scalar("damping"), 0.0);
  EXPECT_EQ(values.scalar("current_max"), 3.0);
  EXPECT_EQ(values.scalar("gap_min"), 0.001);
  EXPECT_EQ(values.scalar("gap_op"), 0.008);
  const std::vector<ParameterSpec> specs = loaded.plant->parameters();
  EXPECT_EQ(specs.size(), 7u);
  test::expect_documented_scalars(specs);
}

TEST(MaglevTest, ListedWithItsDimensions) {
  const auto listings = list_plugins(PluginSearchPath{{test::real_plugin_dir()}});
  auto it = std::find_if(listings.begin(), listings.end(),
                         [](const PluginListing& l) { return l.path.stem() == "maglev"; });
  ASSERT_NE(it, listings.end());
  ASSERT_TRUE(it->info.has_value()) << it->error;
  EXPECT_EQ(it->states, 2);
  EXPECT_EQ(it->inputs, 1);
}

TEST(MaglevTest, OperatingPointIsTheClosedFormEquilibrium) {
  Physics other;
  other.mass = 0.2;
  other.k = 1e-4;
  other.g = 9.0;
  other.damping = 0.3;
  other.current_max = 10.0;
  other.gap_op = 0.015;
  for (const Physics& physics : {Physics{}, other}) {
    const LoadedPlant loaded = load(physics.parameters());
    const OperatingPoint op = loaded.plant->operating_point();
    const double current = physics.current_at(physics.gap_op);
    EXPECT_EQ(op.x, Eigen::Vector2d(physics.gap_op, 0.0));
    ASSERT_EQ(op.u.size(), 1);
    EXPECT_NEAR(op.u(0), current, 1e-15 * current);
    // The magnet carries the ball's weight: k (i* / x)^2 = m g.
    const double force = physics.k * op.u(0) * op.u(0) / (physics.gap_op * physics.gap_op);
    EXPECT_NEAR(force, physics.mass * physics.g, 1e-14 * physics.mass * physics.g);
    const Eigen::VectorXd f = derivatives(*loaded.plant, op.x(0), op.x(1), op.u(0));
    EXPECT_EQ(f(0), 0.0);
    EXPECT_LE(std::abs(f(1)), 1e-12 * physics.g) << f(1);
  }
  // i* = 8 mm sqrt(0.068 9.81 / 3.27e-5) = 1.1426 A with the defaults.
  EXPECT_NEAR(load().plant->operating_point().u(0), 1.14263, 1e-5);
}

TEST(MaglevTest, DerivativesAreTheClosedFormAtArbitraryStates) {
  Physics physics;
  physics.damping = 0.05;
  const LoadedPlant loaded = load(physics.parameters());
  for (const double gap : {0.002, 0.005, 0.008, 0.013, 0.05}) {
    for (const double velocity : {-0.3, 0.0, 0.7}) {
      for (const double current : {0.0, 0.4, 1.1, 2.9}) {
        const Eigen::VectorXd f = derivatives(*loaded.plant, gap, velocity, current);
        EXPECT_EQ(f(0), velocity);
        const double expected = physics.acceleration(gap, velocity, current);
        EXPECT_NEAR(f(1), expected, 1e-13 * (1.0 + std::abs(expected)))
            << "x = " << gap << ", v = " << velocity << ", i = " << current;
      }
    }
  }
}

TEST(MaglevTest, LinearModelIsTheAnalyticJacobian) {
  Physics damped;
  damped.damping = 0.4;
  damped.gap_op = 0.012;
  for (const Physics& physics : {Physics{}, damped}) {
    const LoadedPlant loaded = load(physics.parameters());
    const LinearModel model = loaded.plant->linear_model();
    EXPECT_EQ(model.state_names, loaded.info.state_names);
    EXPECT_EQ(model.input_names, loaded.info.input_names);
    // The formula, and its equilibrium forms 2 g / x and -2 g / i*.
    expect_relative(model.A, physics.a_op(), 1e-13);
    expect_relative(model.B, physics.b_op(), 1e-13);
    EXPECT_NEAR(model.A(1, 0), 2.0 * physics.g / physics.gap_op, 1e-12 * model.A(1, 0));
    EXPECT_NEAR(model.B(1, 0), -2.0 * physics.g / physics.current_at(physics.gap_op),
                1e-12 * std::abs(model.B(1, 0)));
    EXPECT_EQ(model.A(0, 0), 0.0);
    EXPECT_EQ(model.A(0, 1), 1.0);
    EXPECT_EQ(model.B(0, 0), 0.0);
    // Central differences of the truth, the test's own and the framework's.
    const Eigen::MatrixXd numeric =
        central_differences(*loaded.plant, loaded.plant->operating_point());
    expect_relative(model.A, numeric.leftCols(2), 1e-8);
    expect_relative(model.B, numeric.rightCols(1), 1e-8);
    const OperatingPoint op = loaded.plant->operating_point();
    const LinearModel framework = linearize(*loaded.plant, op.x, op.u);
    expect_relative(model.A, framework.A, 1e-5);
    expect_relative(model.B, framework.B, 1e-5);
  }
}

TEST(MaglevTest, OpenLoopPolesArePlusMinusSqrtTwoGOverX) {
  for (const double gap : {0.004, 0.008, 0.02}) {
    Physics physics;
    physics.gap_op = gap;
    const Eigen::VectorXcd eig =
        test::ref::eigenvalues(load(physics.parameters()).plant->linear_model().A);
    const double pole = std::sqrt(2.0 * physics.g / gap);
    EXPECT_NEAR(eig.real().maxCoeff(), pole, 1e-10 * pole) << eig.transpose();
    EXPECT_NEAR(eig.real().minCoeff(), -pole, 1e-10 * pole) << eig.transpose();
    EXPECT_NEAR(eig.imag().cwiseAbs().maxCoeff(), 0.0, 1e-12);
  }
  EXPECT_NEAR(std::sqrt(2.0 * 9.81 / 0.008), 49.52, 0.01);  // The default's, for the header.
  // Damping shifts the pair to (-c/m +- sqrt((c/m)^2 + 8 g / x)) / 2: still one unstable pole.
  Physics damped;
  damped.damping = 0.5;
  const Eigen::VectorXcd eig =
      test::ref::eigenvalues(load(damped.parameters()).plant->linear_model().A);
  const double cm = damped.damping / damped.mass;
  const double root = std::sqrt(cm * cm + 8.0 * damped.g / damped.gap_op);
  EXPECT_NEAR(eig.real().maxCoeff(), (-cm + root) / 2.0, 1e-10 * root);
  EXPECT_NEAR(eig.real().minCoeff(), (-cm - root) / 2.0, 1e-10 * root);
}

TEST(MaglevTest, CurrentIsClampedToZeroAndCurrentMax) {
  const LoadedPlant loaded = load();
  const Plant& plant = *loaded.plant;
  EXPECT_EQ(derivatives(plant, 0.01, 0.1, 7.0), derivatives(plant, 0.01, 0.1, 3.0));
  EXPECT_EQ(derivatives(plant, 0.01, 0.1, 1e9), derivatives(plant, 0.01, 0.1, 3.0));
  EXPECT_EQ(derivatives(plant, 0.01, 0.1, -2.0), derivatives(plant, 0.01, 0.1, 0.0));
  EXPECT_NE(derivatives(plant, 0.01, 0.1, 2.0), derivatives(plant, 0.01, 0.1, 3.0));
  // No current: free fall.
  EXPECT_EQ(derivatives(plant, 0.01, 0.1, -2.0)(1), 9.81);
  Eigen::VectorXd actual(1);
  plant.actual_inputs(Eigen::Vector2d(0.01, 0.0), Eigen::VectorXd::Constant(1, 7.0), actual);
  EXPECT_EQ(actual(0), 3.0);
  plant.actual_inputs(Eigen::Vector2d(0.01, 0.0), Eigen::VectorXd::Constant(1, -1.0), actual);
  EXPECT_EQ(actual(0), 0.0);
  plant.actual_inputs(Eigen::Vector2d(0.01, 0.0), Eigen::VectorXd::Constant(1, 1.5), actual);
  EXPECT_EQ(actual(0), 1.5);

  const LoadedPlant wide = load(with("current_max", 6.0));
  EXPECT_EQ(derivatives(*wide.plant, 0.01, 0.1, 7.0), derivatives(*wide.plant, 0.01, 0.1, 6.0));
  EXPECT_NE(derivatives(*wide.plant, 0.01, 0.1, 7.0), derivatives(plant, 0.01, 0.1, 7.0));
}

TEST(MaglevTest, GapBelowGapMinIsFiniteAndFlat) {
  const Physics physics;
  const LoadedPlant loaded = load();
  const Plant& plant = *loaded.plant;
  const Eigen::VectorXd at_face = derivatives(plant, physics.gap_min, 0.2, 2.0);
  const double expected = physics.acceleration(physics.gap_min, 0.2, 2.0);
  EXPECT_NEAR(at_face(1), expected, 1e-13 * std::abs(expected));
  for (const double gap : {0.0009, 1e-6, 0.0, -0.0, -0.004, -1e3, -1e300}) {
    const Eigen::VectorXd f = derivatives(plant, gap, 0.2, 2.0);
    EXPECT_TRUE(f.allFinite()) << gap;
    EXPECT_EQ(f, at_face) << gap;  // The force of the face, not more.
  }
  // Far away the magnet lets go: the ball falls with g.
  EXPECT_NEAR(derivatives(plant, 1e6, 0.0, 3.0)(1), 9.81, 1e-12);
  EXPECT_TRUE(derivatives(plant, 1e300, 0.0, 3.0).allFinite());
}

TEST(MaglevTest, EachBadParameterIsRefusedClearly) {
  expect_plugin_error([] { load(with("mass", 0.0)); }, Kind::kFactoryThrew,
                      {"maglev", "mass = 0 kg", "ball mass must be > 0", "give mass > 0"});
  expect_plugin_error([] { load(with("mass", -1.0)); }, Kind::kFactoryThrew,
                      {"mass = -1 kg", "give mass > 0"});
  expect_plugin_error([] { load(with("k", 0.0)); }, Kind::kFactoryThrew,
                      {"k = 0 N m^2/A^2", "force constant must be > 0", "give k > 0"});
  expect_plugin_error([] { load(with("g", -9.81)); }, Kind::kFactoryThrew,
                      {"g = -9.81 m/s^2", "gravitational acceleration", "give g > 0"});
  expect_plugin_error([] { load(with("damping", -0.1)); }, Kind::kFactoryThrew,
                      {"damping = -0.1 N s/m", "must be >= 0", "give damping >= 0"});
  expect_plugin_error([] { load(with("current_max", 0.0)); }, Kind::kFactoryThrew,
                      {"current_max = 0 A", "current limit", "give current_max > 0"});
  expect_plugin_error([] { load(with("gap_min", 0.0)); }, Kind::kFactoryThrew,
                      {"gap_min = 0 m", "give gap_min > 0"});
  expect_plugin_error([] { load(with("gap_op", 0.001)); }, Kind::kFactoryThrew,
                      {"gap_op = 0.001 m", "give gap_op > gap_min = 0.001 m"});
  expect_plugin_error([] { load(with("gap_op", -0.008)); }, Kind::kFactoryThrew,
                      {"gap_op = -0.008 m", "give gap_op > gap_min"});
  ParameterSet raised;  // gap_op must clear the gap_min given, not the default one.
  raised.set("gap_min", 0.01);
  expect_plugin_error([&] { load(raised); }, Kind::kFactoryThrew,
                      {"gap_op = 0.008 m", "give gap_op > gap_min = 0.01 m"});
  // Non-finite numbers never reach the plant: the framework names the parameter.
  expect_invalid_argument([] { load(with("mass", std::numeric_limits<double>::quiet_NaN())); },
                          {"'mass'", "NaN or infinite"});
  expect_invalid_argument([] { load(with("mas", 1.0)); },
                          {"has no parameter 'mas'", "did you mean 'mass'"});
}

TEST(MaglevTest, InfeasibleGapOpIsRefusedWithTheLargestFeasibleOne) {
  const Physics physics;
  const double largest = physics.current_max * std::sqrt(physics.k / (physics.mass * physics.g));
  EXPECT_NEAR(largest, 0.0210042, 1e-7);
  const std::string message =
      expect_plugin_error([] { load(with("gap_op", 0.03)); }, Kind::kFactoryThrew,
                          {"gap_op = 0.03 m", "equilibrium current", "above current_max = 3 A",
                           "largest feasible gap_op", "0.0210042 m", "give gap_op <= 0.0210042",
                           "or raise current_max to >= 4.28486 A"});
  // The number the message names is itself accepted, and a hair more is not.
  const std::string key = "give gap_op <= ";
  const std::size_t at = message.find(key);
  ASSERT_NE(at, std::string::npos) << message;
  const double named = std::stod(message.substr(at + key.size()));
  EXPECT_LE(named, largest);
  const LoadedPlant edge = load(with("gap_op", named));
  EXPECT_LE(edge.plant->operating_point().u(0), 3.0);
  EXPECT_GT(edge.plant->operating_point().u(0), 3.0 * (1.0 - 1e-5));
  EXPECT_NO_THROW(load(with("gap_op", largest * (1.0 - 1e-12))));
  expect_plugin_error([&] { load(with("gap_op", largest * (1.0 + 1e-9))); }, Kind::kFactoryThrew,
                      {"above current_max"});
  // More current makes the far gap feasible.
  ParameterSet more;
  more.set("gap_op", 0.03);
  more.set("current_max", 5.0);
  EXPECT_NEAR(load(more).plant->operating_point().u(0), physics.current_at(0.03), 1e-12);
  // A current limit too small for any gap above the face says so.
  expect_plugin_error([] { load(with("current_max", 0.1)); }, Kind::kFactoryThrew,
                      {"gap_op = 0.008 m", "above current_max = 0.1 A",
                       "no gap_op above gap_min = 0.001 m is feasible", "raise current_max"});
}

TEST(MaglevTest, RefusedConfigurationChangesNothing) {
  const LoadedPlant loaded = load(with("current_max", 4.0));
  ParameterSet bad;
  bad.set("current_max", 5.0);
  bad.set("gap_op", 0.5);
  expect_invalid_argument([&] { loaded.plant->configure(bad); }, {"gap_op = 0.5 m"});
  // The limit of the refused configuration was not taken over.
  EXPECT_EQ(loaded.plant->info().input_max, (std::vector<double>{4.0}));
  loaded.plant->configure(with("gap_op", 0.01));
  EXPECT_EQ(loaded.plant->operating_point().x(0), 0.01);
  EXPECT_EQ(loaded.plant->info().input_max, (std::vector<double>{3.0}));
}

TEST(MaglevTest, PassesThePluginCheck) {
  EXPECT_TRUE(testing::plugin_is_consistent(test::real_plugin("maglev")));
  Physics physics;
  physics.damping = 0.2;
  physics.gap_op = 0.015;
  EXPECT_TRUE(testing::plugin_is_consistent(test::real_plugin("maglev"), physics.parameters()));
  // Not merely passed: the operating point is an equilibrium and the model the Jacobian.
  const PlantCheckReport report = check_plugin(test::real_plugin("maglev"));
  for (const auto& item : report.items) {
    EXPECT_EQ(item.level, PlantCheckItem::Level::kPass) << item.check << ": " << item.detail;
  }
  EXPECT_GT(report.items.size(), 5u);
}

}  // namespace maglev_test
}  // namespace
}  // namespace smc
