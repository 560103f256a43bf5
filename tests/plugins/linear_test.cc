// Tests of the generic LTI plant plugin.
#include <gtest/gtest.h>

#include <algorithm>

#include <smc/plugin_loader.h>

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

}  // namespace linear_test
}  // namespace
}  // namespace smc
