// Tests of the reference plant plugin, loaded the way the framework loads it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include <smc/plugin_loader.h>
#include <nlohmann/json.hpp>

#include "plugins/plugin_test_util.h"

namespace smc {
namespace {
namespace aircraft_longitudinal_test {

using Kind = PluginError::Kind;
using test::expect_invalid_argument;
using test::expect_plugin_error;

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::MatrixXd matrix_from_json(const nlohmann::json& rows) {
  Eigen::MatrixXd m(rows.size(), rows.at(0).size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < rows[i].size(); ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j].get<double>();
    }
  }
  return m;
}

class AircraftTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ifstream file(std::string(SMC_TEST_DATA_DIR) + "/aircraft.json");
    ASSERT_TRUE(file) << "cannot open aircraft.json in " << SMC_TEST_DATA_DIR;
    reference_ = nlohmann::json::parse(file);
    a_ = matrix_from_json(reference_.at("A"));
    b_ = matrix_from_json(reference_.at("B"));
  }

  static LoadedPlant load(const ParameterSet& params = {}) {
    return load_plant_library(test::real_plugin("aircraft_longitudinal"), params);
  }

  static ParameterSet with(const std::string& name, double value) {
    ParameterSet params;
    params.set(name, value);
    return params;
  }

  static Eigen::VectorXd derivatives(const Plant& plant, const Eigen::VectorXd& x,
                                     const Eigen::VectorXd& u) {
    Eigen::VectorXd dx(8);
    plant.derivatives(0.0, x, u, dx);
    return dx;
  }

  // A small state inside the elevator limits and a small command.
  static Eigen::VectorXd small_state() {
    Eigen::VectorXd x(8);
    x << 1.5, 0.01, -0.02, 0.015, 10.0, 2.0 * kDeg, 0.05, -0.1;
    return x;
  }
  static Eigen::VectorXd small_input() { return Eigen::Vector2d(-3.0 * kDeg, 0.08); }

  static void expect_near(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected) {
    ASSERT_EQ(actual.size(), expected.size());
    for (Eigen::Index i = 0; i < actual.size(); ++i) {
      EXPECT_NEAR(actual(i), expected(i), 1e-12 * (1.0 + std::abs(expected(i)))) << "row " << i;
    }
  }

  nlohmann::json reference_;
  Eigen::MatrixXd a_;
  Eigen::MatrixXd b_;
};

TEST_F(AircraftTest, InfoNamesUnitsAndVersion) {
  const LoadedPlant loaded = load();
  const PlantInfo& info = loaded.info;
  EXPECT_EQ(info.name, "aircraft_longitudinal");
  EXPECT_EQ(info.version, "1.0.0");
  EXPECT_EQ(info.state_names, reference_.at("state_names").get<std::vector<std::string>>());
  EXPECT_EQ(info.input_names, reference_.at("input_names").get<std::vector<std::string>>());
  EXPECT_EQ(info.state_units,
            (std::vector<std::string>{"ft/s", "rad", "rad/s", "rad", "ft", "rad", "-", "1/s"}));
  EXPECT_EQ(info.input_units, (std::vector<std::string>{"rad", "-"}));
}

TEST_F(AircraftTest, ParametersHaveDefaultsAndUnits) {
  const LoadedPlant loaded = load();
  const ParameterSet& values = loaded.plant->parameter_values();
  EXPECT_EQ(values.scalar("dA_LO"), 0.0);
  EXPECT_EQ(values.scalar("dB_LO"), 0.0);
  EXPECT_EQ(values.scalar("elevator_bandwidth"), 20.0);
  EXPECT_EQ(values.scalar("elevator_min_deg"), -25.0);
  EXPECT_EQ(values.scalar("elevator_max_deg"), 15.0);
  for (const auto& spec : loaded.plant->parameters()) {
    EXPECT_EQ(spec.kind, ParameterKind::kScalar) << spec.name;
    EXPECT_FALSE(spec.unit.empty()) << spec.name;
    EXPECT_NE(spec.description.find("nominal"), std::string::npos) << spec.name;
  }
}

TEST_F(AircraftTest, NominalModelIsExactlyTheReference) {
  const LinearModel model = load().plant->linear_model();
  ASSERT_EQ(model.A.rows(), 8);
  ASSERT_EQ(model.B.cols(), 2);
  EXPECT_EQ(model.A, a_);
  EXPECT_EQ(model.B, b_);
}

TEST_F(AircraftTest, NominalModelIgnoresTruthPerturbations) {
  ParameterSet params;
  params.set("dA_LO", 0.5);
  params.set("dB_LO", -0.25);
  params.set("elevator_bandwidth", 5.0);
  params.set("elevator_min_deg", -10.0);
  const LinearModel model = load(params).plant->linear_model();
  EXPECT_EQ(model.A, a_);
  EXPECT_EQ(model.B, b_);
}

TEST_F(AircraftTest, DerivativesAreLinearInsideTheLimits) {
  const LoadedPlant loaded = load();
  expect_near(derivatives(*loaded.plant, small_state(), small_input()),
              a_ * small_state() + b_ * small_input());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(8);
  EXPECT_EQ(derivatives(*loaded.plant, zero, Eigen::Vector2d::Zero()), zero);
}

TEST_F(AircraftTest, SaturationClampsTheElevatorEffectOnly) {
  const LoadedPlant loaded = load();
  for (const double deflection_deg : {40.0, -60.0}) {
    Eigen::VectorXd x = small_state();
    x(5) = deflection_deg * kDeg;
    const Eigen::VectorXd u = small_input();
    Eigen::VectorXd clamped = x;
    clamped(5) = (deflection_deg > 0 ? 15.0 : -25.0) * kDeg;
    Eigen::VectorXd expected = a_ * clamped + b_ * u;
    // The actuator state itself is not clamped: its own rate sees the real deflection.
    expected(5) = 20.0 * (u(0) - x(5));
    expect_near(derivatives(*loaded.plant, x, u), expected);
  }
}

TEST_F(AircraftTest, ElevatorLimitsAreParameters) {
  ParameterSet params;
  params.set("elevator_min_deg", -5.0);
  params.set("elevator_max_deg", 5.0);
  const LoadedPlant loaded = load(params);
  Eigen::VectorXd x = small_state();
  x(5) = 10.0 * kDeg;
  Eigen::VectorXd clamped = x;
  clamped(5) = 5.0 * kDeg;
  Eigen::VectorXd expected = a_ * clamped + b_ * small_input();
  expected(5) = 20.0 * (small_input()(0) - x(5));
  expect_near(derivatives(*loaded.plant, x, small_input()), expected);
}

TEST_F(AircraftTest, PerturbationOfALoScalesTheAirframe) {
  const LoadedPlant loaded = load(with("dA_LO", 0.5));
  const Eigen::VectorXd x = small_state();
  const Eigen::VectorXd u = small_input();
  Eigen::MatrixXd a = a_;
  a.topLeftCorner(5, 5) *= 1.5;
  expect_near(derivatives(*loaded.plant, x, u), a * x + b_ * u);
}

TEST_F(AircraftTest, PerturbationOfBLoScalesControlEffectiveness) {
  const LoadedPlant loaded = load(with("dB_LO", -0.25));
  const Eigen::VectorXd x = small_state();
  const Eigen::VectorXd u = small_input();
  Eigen::MatrixXd a = a_;
  a.block(0, 5, 5, 2) *= 0.75;  // B_LO C_ACT: the actuator outputs entering the airframe.
  expect_near(derivatives(*loaded.plant, x, u), a * x + b_ * u);
}

TEST_F(AircraftTest, ElevatorBandwidthSetsTheActuatorPole) {
  const LoadedPlant loaded = load(with("elevator_bandwidth", 5.0));
  const Eigen::VectorXd x = small_state();
  const Eigen::VectorXd u = small_input();
  Eigen::MatrixXd a = a_;
  Eigen::MatrixXd b = b_;
  a(5, 5) = -5.0;
  b(5, 0) = 5.0;
  expect_near(derivatives(*loaded.plant, x, u), a * x + b * u);
}

TEST_F(AircraftTest, BadParameterValuesAreRefused) {
  expect_plugin_error([] { load(with("elevator_bandwidth", 0.0)); }, Kind::kFactoryThrew,
                      {"aircraft_longitudinal", "elevator_bandwidth = 0", "> 0"});
  expect_plugin_error([] { load(with("dB_LO", -1.0)); }, Kind::kFactoryThrew,
                      {"dB_LO = -1", "dB_LO > -1"});
  expect_plugin_error([] { load(with("elevator_min_deg", 20.0)); }, Kind::kFactoryThrew,
                      {"elevator_min_deg = 20", "below elevator_max_deg = 15"});
  expect_plugin_error([] { load(with("elevator_max_deg", -1.0)); }, Kind::kFactoryThrew,
                      {"[-25, -1] deg exclude the trim deflection 0"});
  expect_plugin_error([] { load(with("elevator_max_deg", 200.0)); }, Kind::kFactoryThrew,
                      {"+-90 deg"});
  expect_invalid_argument([] { load(with("dB", -0.25)); }, {"has no parameter 'dB'", "dB_LO"});
}

}  // namespace aircraft_longitudinal_test
}  // namespace
}  // namespace smc
