// Tests of the generic LTI plant plugin.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include <smc/plugin_loader.h>
#include <smc/testing/plant_test.h>

#include "plugins/plugin_test_util.h"

namespace smc {
namespace {
namespace linear_test {

using Kind = PluginError::Kind;
using test::expect_invalid_argument;
using test::expect_plugin_error;

LoadedPlant load(const ParameterSet& params) {
  return load_plant_library(test::real_plugin("linear"), params);
}

// A double integrator with a damped second input: n = 3, m = 2.
ParameterSet base() {
  ParameterSet params;
  params.set("A", Eigen::MatrixXd{{0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, {-1.0, -2.0, -3.0}});
  params.set("B", Eigen::MatrixXd{{0.0, 0.0}, {1.0, 0.0}, {0.0, 2.0}});
  return params;
}

Eigen::VectorXd derivatives(const Plant& plant, const Eigen::VectorXd& x,
                            const Eigen::VectorXd& u) {
  Eigen::VectorXd dx(x.size());
  plant.derivatives(0.0, x, u, dx);
  return dx;
}

TEST(LinearPlantTest, ModelComesFromParametersWithDefaultNames) {
  const ParameterSet params = base();
  const LoadedPlant loaded = load(params);
  EXPECT_EQ(loaded.info.name, "linear");
  EXPECT_EQ(loaded.info.version, "1.0.0");
  EXPECT_EQ(loaded.info.state_names, (std::vector<std::string>{"x1", "x2", "x3"}));
  EXPECT_EQ(loaded.info.input_names, (std::vector<std::string>{"u1", "u2"}));
  const LinearModel model = loaded.plant->linear_model();
  EXPECT_EQ(model.A, params.matrix("A"));
  EXPECT_EQ(model.B, params.matrix("B"));
  const Eigen::Vector3d x(1.0, -2.0, 0.5);
  const Eigen::Vector2d u(0.3, -0.7);
  EXPECT_EQ(derivatives(*loaded.plant, x, u), model.A * x + model.B * u);
}

TEST(LinearPlantTest, GivenNamesAreUsed) {
  ParameterSet params = base();
  params.set("state_names", std::vector<std::string>{"p", "v", "a"});
  params.set("input_names", std::vector<std::string>{"force", "jerk"});
  const LoadedPlant loaded = load(params);
  EXPECT_EQ(loaded.info.state_names, (std::vector<std::string>{"p", "v", "a"}));
  EXPECT_EQ(loaded.plant->linear_model().input_names, (std::vector<std::string>{"force", "jerk"}));
}

TEST(LinearPlantTest, SingleInputBMayBeAVector) {
  ParameterSet params;
  params.set("A", Eigen::MatrixXd{{0.0, 1.0}, {-2.0, -3.0}});
  params.set("B", Eigen::VectorXd(Eigen::Vector2d(0.0, 1.0)));
  const LinearModel model = load(params).plant->linear_model();
  EXPECT_EQ(model.B, Eigen::MatrixXd(Eigen::Vector2d(0.0, 1.0)));
}

TEST(LinearPlantTest, InputLimitsSaturateTheTruthOnly) {
  ParameterSet params = base();
  params.set("input_min", Eigen::VectorXd(Eigen::Vector2d(-1.0, -0.5)));
  params.set("input_max", Eigen::VectorXd(Eigen::Vector2d(1.0, 0.5)));
  const LoadedPlant loaded = load(params);
  const LinearModel model = loaded.plant->linear_model();
  EXPECT_EQ(model.B, params.matrix("B"));  // The nominal model knows no limits.
  const Eigen::Vector3d x(0.1, 0.2, 0.3);
  EXPECT_EQ(derivatives(*loaded.plant, x, Eigen::Vector2d(5.0, -5.0)),
            model.A * x + model.B * Eigen::Vector2d(1.0, -0.5));
  EXPECT_EQ(derivatives(*loaded.plant, x, Eigen::Vector2d(0.2, 0.1)),
            model.A * x + model.B * Eigen::Vector2d(0.2, 0.1));
}

TEST(LinearPlantTest, OneSidedLimitLeavesTheOtherSideOpen) {
  ParameterSet params = base();
  params.set("input_max", Eigen::VectorXd(Eigen::Vector2d(1.0, 1.0)));
  const LoadedPlant loaded = load(params);
  const LinearModel model = loaded.plant->linear_model();
  const Eigen::Vector3d x = Eigen::Vector3d::Zero();
  EXPECT_EQ(derivatives(*loaded.plant, x, Eigen::Vector2d(3.0, -1e6)),
            model.B * Eigen::Vector2d(1.0, -1e6));
}

TEST(LinearPlantTest, UnconfiguredPlantReportsNoDimensions) {
  const auto listings = list_plugins(PluginSearchPath{{test::real_plugin_dir()}});
  auto it = std::find_if(listings.begin(), listings.end(),
                         [](const PluginListing& l) { return l.path.stem() == "linear"; });
  ASSERT_NE(it, listings.end());
  ASSERT_TRUE(it->info.has_value()) << it->error;
  EXPECT_TRUE(it->info->state_names.empty());
  EXPECT_TRUE(it->info->input_names.empty());
}

TEST(LinearPlantTest, MissingMatricesAreNamed) {
  expect_invalid_argument([] { load({}); }, {"'linear' needs parameter 'A'"});
  ParameterSet only_a;
  only_a.set("A", Eigen::MatrixXd(Eigen::MatrixXd::Identity(2, 2)));
  expect_invalid_argument([&] { load(only_a); }, {"needs parameter 'B'"});
}

TEST(LinearPlantTest, SizeErrorsAreClear) {
  ParameterSet params = base();
  params.set("A", Eigen::MatrixXd(Eigen::MatrixXd::Zero(3, 2)));
  expect_plugin_error([&] { load(params); }, Kind::kFactoryThrew, {"A must be square", "got 3x2"});

  params = base();
  params.set("B", Eigen::MatrixXd(Eigen::MatrixXd::Zero(2, 2)));
  expect_plugin_error([&] { load(params); }, Kind::kFactoryThrew,
                      {"B must have n = 3 rows", "got 2x2"});

  params = base();
  params.set("B", Eigen::MatrixXd(Eigen::MatrixXd::Zero(1, 3)));
  expect_plugin_error([&] { load(params); }, Kind::kFactoryThrew,
                      {"got 1x3", "write B as a column"});

  params = base();
  params.set("state_names", std::vector<std::string>{"p", "v"});
  expect_plugin_error([&] { load(params); }, Kind::kFactoryThrew,
                      {"state_names has 2 names but the plant has 3 states"});

  params = base();
  params.set("input_names", std::vector<std::string>{"f", "f"});
  expect_plugin_error([&] { load(params); }, Kind::kFactoryThrew, {"input_names names 'f' twice"});

  params = base();
  params.set("input_min", Eigen::VectorXd(Eigen::VectorXd::Zero(3)));
  expect_plugin_error([&] { load(params); }, Kind::kFactoryThrew,
                      {"input_min has 3 entries but B has 2 columns"});

  params = base();
  params.set("input_min", Eigen::VectorXd(Eigen::Vector2d(0.0, 2.0)));
  params.set("input_max", Eigen::VectorXd(Eigen::Vector2d(1.0, 1.0)));
  expect_plugin_error([&] { load(params); }, Kind::kFactoryThrew,
                      {"input 'u2' has input_min 2", "above input_max 1"});
}

// The arithmetic of the plant before it had an operating point: A x, then each column of B
// times its (clamped) input, added in turn.
Eigen::VectorXd before_operating_point(const LinearModel& model, const Eigen::VectorXd& x,
                                       const Eigen::VectorXd& u) {
  Eigen::VectorXd dx = model.A * x;
  for (Eigen::Index j = 0; j < model.B.cols(); ++j) dx += model.B.col(j) * u(j);
  return dx;
}

ParameterSet with_operating_point() {
  ParameterSet params = base();
  params.set("x_op", Eigen::VectorXd(Eigen::Vector3d(0.7, -1.3, 2.1)));
  params.set("u_op", Eigen::VectorXd(Eigen::Vector2d(0.25, -4.5)));
  return params;
}

TEST(LinearPlantTest, OperatingPointIsAnExactEquilibrium) {
  const ParameterSet params = with_operating_point();
  const LoadedPlant loaded = load(params);
  const OperatingPoint op = loaded.plant->operating_point();
  EXPECT_EQ(op.x, params.vector("x_op"));
  EXPECT_EQ(op.u, params.vector("u_op"));
  EXPECT_EQ(derivatives(*loaded.plant, op.x, op.u), Eigen::VectorXd::Zero(3));
  // The model stays (A, B), the exact Jacobian there.
  const LinearModel model = loaded.plant->linear_model();
  EXPECT_EQ(model.A, params.matrix("A"));
  EXPECT_EQ(model.B, params.matrix("B"));
  EXPECT_TRUE(loaded.info.linear_model_is_jacobian);
  EXPECT_TRUE(testing::plugin_is_consistent(test::real_plugin("linear"), params));
  // Also within the input limits.
  ParameterSet limited = params;
  limited.set("input_min", Eigen::VectorXd(Eigen::Vector2d(0.0, -5.0)));
  limited.set("input_max", Eigen::VectorXd(Eigen::Vector2d(1.0, -4.0)));
  const LoadedPlant bounded = load(limited);
  EXPECT_EQ(derivatives(*bounded.plant, op.x, op.u), Eigen::VectorXd::Zero(3));
  EXPECT_TRUE(testing::plugin_is_consistent(test::real_plugin("linear"), limited));
}

TEST(LinearPlantTest, DerivativesAreAAboutTheOperatingPoint) {
  ParameterSet params = with_operating_point();
  params.set("input_min", Eigen::VectorXd(Eigen::Vector2d(-1.0, -6.0)));
  params.set("input_max", Eigen::VectorXd(Eigen::Vector2d(1.0, 6.0)));
  const LoadedPlant loaded = load(params);
  const Eigen::MatrixXd a = params.matrix("A");
  const Eigen::MatrixXd b = params.matrix("B");
  const Eigen::VectorXd x_op = params.vector("x_op");
  const Eigen::VectorXd u_op = params.vector("u_op");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d x(uniform(rng), uniform(rng), uniform(rng));
    const Eigen::Vector2d u(uniform(rng) / 3.0, 2.0 * uniform(rng));  // Inside the limits.
    const Eigen::VectorXd expected = a * (x - x_op) + b * (u - u_op);
    const Eigen::VectorXd f = derivatives(*loaded.plant, x, u);
    for (Eigen::Index i = 0; i < 3; ++i) {
      EXPECT_NEAR(f(i), expected(i), 1e-14 * (1.0 + expected.cwiseAbs().maxCoeff()));
    }
  }
  // Beyond the limits the clamped input counts: u_a - u_op.
  const Eigen::Vector3d x(0.1, 0.2, 0.3);
  const Eigen::VectorXd clamped = a * (x - x_op) + b * (Eigen::Vector2d(1.0, -6.0) - u_op);
  EXPECT_TRUE(derivatives(*loaded.plant, x, Eigen::Vector2d(9.0, -9.0)).isApprox(clamped, 1e-14));
  // A nonzero x_op alone (u_op zeros) shifts the state only.
  ParameterSet state_only = base();
  state_only.set("x_op", Eigen::VectorXd(Eigen::Vector3d(1.0, 0.0, 0.0)));
  const LoadedPlant shifted = load(state_only);
  EXPECT_EQ(shifted.plant->operating_point().u, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(derivatives(*shifted.plant, Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector2d::Zero()),
            Eigen::VectorXd::Zero(3));
  EXPECT_EQ(derivatives(*shifted.plant, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero()),
            Eigen::VectorXd(-a.col(0)));
}

TEST(LinearPlantTest, WithoutOperatingPointTheDerivativesAreBitwiseAsBefore) {
  const ParameterSet params = base();
  const LoadedPlant plain = load(params);
  ParameterSet zeros = base();  // Zeros given explicitly are the default.
  zeros.set("x_op", Eigen::VectorXd(Eigen::VectorXd::Zero(3)));
  zeros.set("u_op", Eigen::VectorXd(Eigen::VectorXd::Zero(2)));
  const LoadedPlant given = load(zeros);
  const LinearModel model = plain.plant->linear_model();
  EXPECT_EQ(plain.plant->operating_point().x, Eigen::VectorXd::Zero(3));
  EXPECT_EQ(plain.plant->operating_point().u, Eigen::VectorXd::Zero(2));
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d x(normal(rng), 10.0 * normal(rng), 1e-3 * normal(rng));
    const Eigen::Vector2d u(normal(rng), 100.0 * normal(rng));
    const Eigen::VectorXd f = derivatives(*plain.plant, x, u);
    // Bit for bit the arithmetic it always had, and A x + B u to rounding.
    EXPECT_EQ(f, before_operating_point(model, x, u)) << "x = " << x.transpose();
    EXPECT_EQ(derivatives(*given.plant, x, u), f);
    EXPECT_TRUE(f.isApprox(model.A * x + model.B * u, 1e-14));
  }
  // With one input, A x + B u is that same arithmetic, bit for bit.
  ParameterSet single;
  single.set("A", Eigen::MatrixXd{{0.0, 1.0}, {-2.0, -3.0}});
  single.set("B", Eigen::MatrixXd{{0.5}, {1.0}});
  const LoadedPlant one = load(single);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d x(normal(rng), normal(rng));
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, normal(rng));
    EXPECT_EQ(derivatives(*one.plant, x, u),
              Eigen::VectorXd(single.matrix("A") * x + single.matrix("B") * u));
  }
}

TEST(LinearPlantTest, OperatingPointErrorsNameTheParameter) {
  ParameterSet params = base();
  params.set("x_op", Eigen::VectorXd(Eigen::Vector2d(1.0, 2.0)));
  expect_plugin_error([&] { load(params); }, Kind::kFactoryThrew,
                      {"x_op has 2 entries but the plant has 3 states", "leave x_op out"});

  params = base();
  params.set("u_op", Eigen::VectorXd(Eigen::Vector3d(1.0, 2.0, 3.0)));
  expect_plugin_error([&] { load(params); }, Kind::kFactoryThrew,
                      {"u_op has 3 entries but the plant has 2 inputs", "leave u_op out"});

  params = base();
  params.set("u_op", Eigen::VectorXd(Eigen::Vector2d(0.0, 2.0)));
  params.set("input_max", Eigen::VectorXd(Eigen::Vector2d(1.0, 1.0)));
  expect_plugin_error([&] { load(params); }, Kind::kFactoryThrew,
                      {"u_op entry 2 (input 'u2')", "outside its limits", "give u_op within"});

  params = base();
  params.set("x_op",
             Eigen::VectorXd(Eigen::Vector3d(0.0, std::numeric_limits<double>::infinity(), 0.0)));
  expect_invalid_argument([&] { load(params); }, {"'x_op'", "NaN or infinite"});
  params = base();
  params.set("u_op",
             Eigen::VectorXd(Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0)));
  expect_invalid_argument([&] { load(params); }, {"'u_op'", "NaN or infinite"});
}

}  // namespace linear_test
}  // namespace
}  // namespace smc
