// Tests of the reference plant plugin, loaded the way the framework loads it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <tuple>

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
  for (const char* name : {"d_Xu", "d_Xalpha", "d_Xtheta", "d_Zu", "d_Zalpha", "d_Zq", "d_Ztheta",
                           "d_Malpha", "d_Mq", "d_XdTH", "d_ZdE", "d_MdE", "d_MdTH"}) {
    EXPECT_EQ(values.scalar(name), 0.0) << name;
  }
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

// The plugin's own RK4 step (SMC_PLANT_RK4_STEP) against RK4 written here over its
// derivatives: the same to rounding (inlined, Eigen may take other vector paths through the
// same sums), inside the elevator limits and beyond them, perturbed or not.
TEST_F(AircraftTest, ItsOwnRk4StepIsRk4OfItsDerivatives) {
  for (const ParameterSet& params : {ParameterSet{}, with("dA_LO", 0.5), with("dB_LO", -0.25)}) {
    const LoadedPlant loaded = load(params);
    const Plant& plant = *loaded.plant;
    for (const double elevator_deg : {2.0, -40.0, 30.0}) {
      Eigen::VectorXd x = small_state();
      x(5) = elevator_deg * kDeg;
      const Eigen::VectorXd u = small_input();
      for (const double h : {1e-3, 0.02, 0.5}) {
        const double t0 = 1.25;
        const double t1 = t0 + h;
        // Entry by entry, in the order the simulator documents.
        const double hh = 0.5 * h;
        Eigen::VectorXd k1(8), k2(8), k3(8), k4(8), tmp(8), expected(8);
        plant.derivatives(t0, x, u, k1);
        for (int i = 0; i < 8; ++i) tmp(i) = x(i) + hh * k1(i);
        plant.derivatives(t0 + hh, tmp, u, k2);
        for (int i = 0; i < 8; ++i) tmp(i) = x(i) + hh * k2(i);
        plant.derivatives(t0 + hh, tmp, u, k3);
        for (int i = 0; i < 8; ++i) tmp(i) = x(i) + h * k3(i);
        plant.derivatives(t1, tmp, u, k4);
        const double h6 = h / 6.0;
        for (int i = 0; i < 8; ++i) {
          expected(i) = x(i) + h6 * (k1(i) + 2.0 * k2(i) + 2.0 * k3(i) + k4(i));
        }
        Eigen::VectorXd own = x;
        ASSERT_TRUE(plant.rk4_step(t0, t1, u, own));
        for (Eigen::Index i = 0; i < 8; ++i) {
          EXPECT_NEAR(own(i), expected(i), 1e-14 * (1.0 + std::abs(expected(i))))
              << "state " << i << ", elevator " << elevator_deg << " deg, h = " << h;
        }
        EXPECT_NE(own, x);  // It moved.
      }
    }
  }
  Eigen::VectorXd wrong(7);
  EXPECT_THROW((void)load().plant->rk4_step(0.0, 0.1, small_input(), wrong), InvalidArgument);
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

// One derivative parameter: the entry of the 8-state A of Eq. 26 it scales (B_LO entries sit in
// the B_LO C_ACT block, columns dE = 5 and dTH = 6) and the paper's value of that entry.
struct DerivativeCase {
  const char* name;
  Eigen::Index row;
  Eigen::Index col;
  double paper_value;
};

const DerivativeCase kDerivativeCases[] = {
    {"d_Xu", 0, 0, -0.0149},     {"d_Xalpha", 0, 1, -41.8},  {"d_Xtheta", 0, 3, -32.17},
    {"d_Zu", 1, 0, -0.0001},     {"d_Zalpha", 1, 1, -0.523}, {"d_Zq", 1, 2, 0.9985},
    {"d_Ztheta", 1, 3, -0.0018}, {"d_Malpha", 2, 1, -3.79},  {"d_Mq", 2, 2, -0.422},
    {"d_XdTH", 0, 6, 13.71},     {"d_ZdE", 1, 5, -0.045},    {"d_MdE", 2, 5, -4.712},
    {"d_MdTH", 2, 6, -0.0019},
};

// The truth Jacobian from the exact linearity of derivatives() inside the limits: column j is
// f(h e_j, 0) / h (h keeps the elevator deflection inside its limits); B from f(0, h e_k) / h.
void truth_jacobian(const Plant& plant, Eigen::MatrixXd& a, Eigen::MatrixXd& b) {
  constexpr double h = 0.01;
  a.resize(8, 8);
  b.resize(8, 2);
  Eigen::VectorXd dx(8);
  for (Eigen::Index j = 0; j < 8; ++j) {
    plant.derivatives(0.0, h * Eigen::VectorXd::Unit(8, j), Eigen::Vector2d::Zero(), dx);
    a.col(j) = dx / h;
  }
  for (Eigen::Index k = 0; k < 2; ++k) {
    plant.derivatives(0.0, Eigen::VectorXd::Zero(8), h * Eigen::Vector2d::Unit(k), dx);
    b.col(k) = dx / h;
  }
}

void expect_matrix_near(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected,
                        const std::string& what) {
  ASSERT_EQ(actual.rows(), expected.rows());
  ASSERT_EQ(actual.cols(), expected.cols());
  for (Eigen::Index i = 0; i < actual.rows(); ++i) {
    for (Eigen::Index j = 0; j < actual.cols(); ++j) {
      EXPECT_NEAR(actual(i, j), expected(i, j), 1e-12 * (1.0 + std::abs(expected(i, j))))
          << what << " (" << i << ", " << j << ")";
    }
  }
}

TEST_F(AircraftTest, EachDerivativeParameterScalesOnlyItsOwnEntry) {
  for (const DerivativeCase& c : kDerivativeCases) {
    SCOPED_TRACE(c.name);
    // The reference data hold the paper's value where the parameter acts.
    ASSERT_EQ(a_(c.row, c.col), c.paper_value);
    const LoadedPlant loaded = load(with(c.name, 0.3));
    Eigen::MatrixXd a;
    Eigen::MatrixXd b;
    truth_jacobian(*loaded.plant, a, b);
    EXPECT_NEAR(a(c.row, c.col), 1.3 * c.paper_value, 1e-12 * std::abs(c.paper_value));
    Eigen::MatrixXd expected = a_;
    expected(c.row, c.col) = 1.3 * c.paper_value;
    expect_matrix_near(a, expected, std::string(c.name) + ": A");
    expect_matrix_near(b, b_, std::string(c.name) + ": B");
    EXPECT_FALSE(loaded.info.linear_model_is_jacobian);
  }
}

TEST_F(AircraftTest, DerivativeParametersAtTheirLimitsAreAccepted) {
  // -1 removes an A_LO term, 10 is +1000%; B_LO entries accept any change > -1.
  for (const auto& [name, value, row, col] :
       {std::tuple{"d_Zq", -1.0, 1, 2}, std::tuple{"d_Mq", 10.0, 2, 2},
        std::tuple{"d_MdE", -0.99, 2, 5}, std::tuple{"d_XdTH", 20.0, 0, 6}}) {
    SCOPED_TRACE(name);
    Eigen::MatrixXd a;
    Eigen::MatrixXd b;
    truth_jacobian(*load(with(name, value)).plant, a, b);
    Eigen::MatrixXd expected = a_;
    expected(row, col) *= 1.0 + value;
    expect_matrix_near(a, expected, name);
  }
}

TEST_F(AircraftTest, DerivativeParametersComposeWithTheWholeMatrixChanges) {
  ParameterSet params;
  params.set("dA_LO", 0.5);
  params.set("d_Xtheta", 0.2);
  params.set("dB_LO", -0.25);
  params.set("d_MdE", 0.1);
  Eigen::MatrixXd a;
  Eigen::MatrixXd b;
  truth_jacobian(*load(params).plant, a, b);
  Eigen::MatrixXd expected = a_;
  expected.topLeftCorner(5, 5) *= 1.5;
  expected.block(0, 5, 5, 2) *= 0.75;
  expected(0, 3) = -32.17 * 1.5 * 1.2;
  expected(2, 5) = -4.712 * 0.75 * 1.1;
  expect_matrix_near(a, expected, "A");
  expect_matrix_near(b, b_, "B");
}

TEST_F(AircraftTest, DerivativeParametersLeaveTheNominalModel) {
  ParameterSet params;
  for (const DerivativeCase& c : kDerivativeCases) params.set(c.name, 0.2);
  const LoadedPlant loaded = load(params);
  const LinearModel model = loaded.plant->linear_model();
  EXPECT_EQ(model.A, a_);
  EXPECT_EQ(model.B, b_);
  EXPECT_FALSE(loaded.info.linear_model_is_jacobian);
  // Unperturbed, the nominal model is the truth's Jacobian and says so.
  const LoadedPlant nominal = load();
  EXPECT_TRUE(nominal.info.linear_model_is_jacobian);
  Eigen::MatrixXd a;
  Eigen::MatrixXd b;
  truth_jacobian(*nominal.plant, a, b);
  expect_matrix_near(a, a_, "A");
  expect_matrix_near(b, b_, "B");
}

TEST_F(AircraftTest, BadDerivativeParametersAreRefused) {
  expect_plugin_error([] { load(with("d_Xu", -1.5)); }, Kind::kFactoryThrew,
                      {"d_Xu = -1.5", "X_u = -0.0149", "d_Xu >= -1"});
  expect_plugin_error([] { load(with("d_Malpha", 11.0)); }, Kind::kFactoryThrew,
                      {"d_Malpha = 11", "M_alpha = -3.79", "give a fraction, e.g. 0.1 for +10%"});
  expect_plugin_error([] { load(with("d_Xtheta", 50.0)); }, Kind::kFactoryThrew,
                      {"d_Xtheta = 50", "give a fraction"});
  expect_plugin_error([] { load(with("d_MdE", -1.0)); }, Kind::kFactoryThrew,
                      {"d_MdE = -1", "M_dE = -4.712", "d_MdE > -1"});
  expect_plugin_error([] { load(with("d_ZdE", -2.0)); }, Kind::kFactoryThrew,
                      {"d_ZdE = -2", "d_ZdE > -1"});
  // The kinematic rows are not derivatives and have no parameter.
  expect_invalid_argument([] { load(with("d_Htheta", 0.1)); }, {"has no parameter 'd_Htheta'"});
}

}  // namespace aircraft_longitudinal_test
}  // namespace
}  // namespace smc
