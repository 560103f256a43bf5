/// @file aircraft_longitudinal.cc
/// The reference plant of Thukral & Innocenti, "Controls Design Challenge: A Variable Structure
/// Approach": longitudinal dynamics of the AIAA design-challenge aircraft at Mach 0.6 and
/// 39,800 ft (Eq. 24) with elevator actuator and engine lag (Eq. 25), augmented as in Eq. 26.
///
/// State  [u, alpha, q, theta, h, dE, dTH, dTH_dot], inputs [dE_cmd, dTH_cmd].
///
/// The nominal model (linear_model()) is always the paper's design model, Eq. 26. The truth
/// model (derivatives()) adds what the paper simulates: elevator saturation (+15/-25 deg on the
/// deflection entering the airframe) and the perturbations of example 3 (fractional changes of
/// A_LO and B_LO, a slower elevator actuator), plus a fractional change of each nonzero
/// stability and control derivative for element-wise Monte Carlo studies.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include <smc/plugin_api.h>

namespace {

using Matrix5 = Eigen::Matrix<double, 5, 5>;
using Matrix52 = Eigen::Matrix<double, 5, 2>;
using Matrix3 = Eigen::Matrix<double, 3, 3>;
using Matrix32 = Eigen::Matrix<double, 3, 2>;
using Matrix23 = Eigen::Matrix<double, 2, 3>;
using Vector5 = Eigen::Matrix<double, 5, 1>;

// Paper appendix: airframe x_a = [u, alpha, q, theta, h], u_a = [dE, dTH].
Matrix5 a_lo() {
  Matrix5 a;
  a << -0.0149, -41.8, 0, -32.17, 0,        //
      -0.0001, -0.523, 0.9985, -0.0018, 0,  //
      0, -3.79, -0.422, 0, 0,               //
      0, 0, 1, 0, 0,                        //
      0, -568.1, 0, 568.1, 0;
  return a;
}

Matrix52 b_lo() {
  Matrix52 b;
  b << 0, 13.71,        //
      -0.045, 0,        //
      -4.712, -0.0019,  //
      0, 0,             //
      0, 0;
  return b;
}

// Actuators r = [dE, dTH, dTH_dot] driven by u_C = [dE_cmd, dTH_cmd]; u_a = C_ACT r.
Matrix3 a_act() {
  Matrix3 a;
  a << -20, 0, 0,  //
      0, 0, 1,     //
      0, -20, -21;
  return a;
}

Matrix32 b_act() {
  Matrix32 b;
  b << 20, 0,  //
      0, 0,    //
      0, 10;
  return b;
}

Matrix23 c_act() {
  Matrix23 c;
  c << 1, 0, 0,  //
      0, 1, 0;
  return c;
}

// The nonzero derivatives of the force and moment rows (u', alpha', q') of A_LO and B_LO, each
// with its own truth-only fractional change; the kinematic rows (theta', h') are not varied.
struct Derivative {
  const char* name;     // Parameter name.
  const char* symbol;   // The derivative it scales.
  const char* meaning;  // What the entry is, with its unit.
  int row;              // Row of A_LO or B_LO.
  int col;              // Column of A_LO, or of B_LO when control.
  bool control;         // B_LO entry (scaled by dB_LO too), else A_LO (scaled by dA_LO).
};

constexpr std::array<Derivative, 13> kDerivatives{{
    {"d_Xu", "X_u", "dot-u/u, speed damping, 1/s", 0, 0, false},
    {"d_Xalpha", "X_alpha", "dot-u/alpha, ft/s^2/rad", 0, 1, false},
    {"d_Xtheta", "X_theta", "dot-u/theta, the gravity term, ft/s^2/rad", 0, 3, false},
    {"d_Zu", "Z_u", "dot-alpha/u, rad/ft", 1, 0, false},
    {"d_Zalpha", "Z_alpha", "dot-alpha/alpha, lift slope, 1/s", 1, 1, false},
    {"d_Zq", "Z_q", "dot-alpha/q, dimensionless", 1, 2, false},
    {"d_Ztheta", "Z_theta", "dot-alpha/theta, 1/s", 1, 3, false},
    {"d_Malpha", "M_alpha", "dot-q/alpha, static stability, 1/s^2", 2, 1, false},
    {"d_Mq", "M_q", "dot-q/q, pitch damping, 1/s", 2, 2, false},
    {"d_XdTH", "X_dTH", "dot-u/dTH, thrust, ft/s^2", 0, 1, true},
    {"d_ZdE", "Z_dE", "dot-alpha/dE, 1/s", 1, 0, true},
    {"d_MdE", "M_dE", "dot-q/dE, elevator effectiveness, 1/s^2", 2, 0, true},
    {"d_MdTH", "M_dTH", "dot-q/dTH, rad/s^2", 2, 1, true},
}};

double nominal_value(const Derivative& d) {
  return d.control ? b_lo()(d.row, d.col) : a_lo()(d.row, d.col);
}

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Shortest readable form of a value for messages ("-25", "0.5", "1e-07").
std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

class AircraftLongitudinal final : public smc::Plant {
 protected:
  smc::PlantInfo do_info() const override {
    smc::PlantInfo info;
    info.name = "aircraft_longitudinal";
    info.version = "1.0.0";
    info.description =
        "AIAA design-challenge aircraft, longitudinal, Mach 0.6 / 39,800 ft, with actuators "
        "(Thukral & Innocenti)";
    info.state_names = {"u", "alpha", "q", "theta", "h", "dE", "dTH", "dTH_dot"};
    info.state_units = {"ft/s", "rad", "rad/s", "rad", "ft", "rad", "-", "1/s"};
    info.input_names = {"dE_cmd", "dTH_cmd"};
    info.input_units = {"rad", "-"};
    // Limits of the inputs as they act on the airframe (see do_actual_inputs).
    constexpr double kInf = std::numeric_limits<double>::infinity();
    info.input_min = {elevator_min_, -kInf};
    info.input_max = {elevator_max_, kInf};
    // The nominal model is the truth's Jacobian only while no truth-only parameter perturbs it.
    info.linear_model_is_jacobian = nominal_truth_;
    return info;
  }

  std::vector<smc::ParameterSpec> do_parameters() const override {
    using smc::ParameterKind;
    const std::string truth_only =
        " Truth model only: the nominal design model (Eq. 26) does not change.";
    std::vector<smc::ParameterSpec> specs = {
        {"dA_LO", ParameterKind::kScalar,
         "Fractional change of the airframe matrix A_LO: the truth uses A_LO (1 + dA_LO); 0.5 "
         "is the paper's 50% perturbation." +
             truth_only,
         "-", 0.0},
        {"dB_LO", ParameterKind::kScalar,
         "Fractional change of the control effectiveness B_LO: the truth uses B_LO (1 + dB_LO); "
         "-0.25 is a 25% loss. Must be > -1." +
             truth_only,
         "-", 0.0},
        {"elevator_bandwidth", ParameterKind::kScalar,
         "Break frequency of the elevator actuator, d(dE)/dt = w (dE_cmd - dE); nominal 20, the "
         "paper's 75% decrease is 5. Must be > 0." +
             truth_only,
         "rad/s", 20.0},
        {"elevator_min_deg", ParameterKind::kScalar,
         "Lower limit of the elevator deflection entering the airframe (the actuator state "
         "itself is not clamped). Must be <= 0 and below elevator_max_deg." +
             truth_only,
         "deg", -25.0},
        {"elevator_max_deg", ParameterKind::kScalar,
         "Upper limit of the elevator deflection entering the airframe (the actuator state "
         "itself is not clamped). Must be >= 0 and above elevator_min_deg." +
             truth_only,
         "deg", 15.0},
    };
    for (const Derivative& d : kDerivatives) {
      const std::string symbol = d.symbol;
      const std::string whole = d.control ? "dB_LO" : "dA_LO";
      specs.push_back({d.name, ParameterKind::kScalar,
                       "Fractional change of " + symbol + " = " + d.meaning + " (nominal " +
                           number(nominal_value(d)) + "): the truth uses " + symbol + " (1 + " +
                           whole + ") (1 + " + d.name + ")." +
                           (d.control ? " Must be > -1." : " Must be in [-1, 10].") + truth_only,
                       "-", 0.0});
    }
    return specs;
  }

  void do_configure(const smc::ParameterSet& p) override {
    const double d_a = p.scalar("dA_LO");
    const double d_b = p.scalar("dB_LO");
    const double bandwidth = p.scalar("elevator_bandwidth");
    const double min_deg = p.scalar("elevator_min_deg");
    const double max_deg = p.scalar("elevator_max_deg");
    if (!(d_b > -1.0)) {
      throw smc::InvalidArgument(
          "dB_LO = " + number(d_b) +
          " removes (or reverses) the control effectiveness B_LO (1 + dB_LO); give dB_LO > -1, "
          "e.g. -0.25 for a 25% loss");
    }
    if (!(bandwidth > 0.0)) {
      throw smc::InvalidArgument("elevator_bandwidth = " + number(bandwidth) +
                                 " rad/s makes the elevator actuator stall or diverge; give a "
                                 "break frequency > 0 (nominal 20)");
    }
    if (!(min_deg < max_deg)) {
      throw smc::InvalidArgument("elevator_min_deg = " + number(min_deg) +
                                 " must be below elevator_max_deg = " + number(max_deg) +
                                 " (the paper uses -25 and 15)");
    }
    if (min_deg > 0.0 || max_deg < 0.0) {
      throw smc::InvalidArgument(
          "the elevator limits [" + number(min_deg) + ", " + number(max_deg) +
          "] deg exclude the trim deflection 0 the model is linearized about; give "
          "elevator_min_deg <= 0 <= elevator_max_deg");
    }
    if (min_deg < -90.0 || max_deg > 90.0) {
      throw smc::InvalidArgument("the elevator limits [" + number(min_deg) + ", " +
                                 number(max_deg) +
                                 "] deg go beyond +-90 deg; give limits in degrees, not radians "
                                 "or percent");
    }
    Matrix5 a_truth = (1.0 + d_a) * a_lo();
    Matrix52 b_truth = (1.0 + d_b) * b_lo();
    bool derivatives_nominal = true;
    for (const Derivative& d : kDerivatives) {
      const double change = p.scalar(d.name);
      // The messages' parts, written only for a refusal (a Monte Carlo configures a plant per
      // sample).
      const auto what = [&] { return std::string(d.name) + " = " + number(change); };
      const auto entry = [&] { return std::string(d.symbol) + " = " + number(nominal_value(d)); };
      if (d.control && !(change > -1.0)) {
        throw smc::InvalidArgument(what() + " removes (or reverses) the control effectiveness " +
                                   entry() + "; give " + d.name +
                                   " > -1, e.g. -0.25 for a 25% loss");
      }
      if (!d.control && !(change >= -1.0)) {
        throw smc::InvalidArgument(what() + " reverses the sign of " + entry() + "; give " +
                                   d.name + " >= -1 (-1 removes the term)");
      }
      if (!d.control && std::abs(change) > 10.0) {
        throw smc::InvalidArgument(what() + " changes " + entry() +
                                   " by more than 1000%, likely a percentage; give a fraction, "
                                   "e.g. 0.1 for +10%");
      }
      (d.control ? b_truth(d.row, d.col) : a_truth(d.row, d.col)) *= 1.0 + change;
      derivatives_nominal = derivatives_nominal && change == 0.0;
    }
    nominal_truth_ = d_a == 0.0 && d_b == 0.0 && bandwidth == 20.0 && derivatives_nominal;
    a_truth_ = a_truth;
    b_truth_ = b_truth;
    bandwidth_ = bandwidth;
    elevator_min_ = min_deg * kDegToRad;
    elevator_max_ = max_deg * kDegToRad;
  }

  // Eq. 26: A_A = [A_LO, B_LO C_ACT; 0, A_ACT], B_A = [0; B_ACT], always nominal.
  smc::LinearModel do_linear_model() const override {
    smc::LinearModel model;
    model.A = Eigen::MatrixXd::Zero(8, 8);
    model.A.topLeftCorner<5, 5>() = a_lo();
    model.A.topRightCorner<5, 3>() = b_lo() * c_act();
    model.A.bottomRightCorner<3, 3>() = a_act();
    model.B = Eigen::MatrixXd::Zero(8, 2);
    model.B.bottomRows<3>() = b_act();
    return model;
  }

  // What reaches the airframe: the saturated elevator deflection and the throttle position.
  void do_actual_inputs(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& /*u*/,
                        Eigen::Ref<Eigen::VectorXd> actual) const override {
    actual(0) = std::clamp(x(5), elevator_min_, elevator_max_);
    actual(1) = x(6);
  }

  void do_derivatives(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    const Vector5 airframe = x.head<5>();
    const double elevator = x(5);
    const Eigen::Vector2d effectors(std::clamp(elevator, elevator_min_, elevator_max_), x(6));
    dx.head<5>() = a_truth_ * airframe + b_truth_ * effectors;
    dx(5) = bandwidth_ * (u(0) - elevator);
    // Engine: d(dTH)/dt = dTH_dot, d(dTH_dot)/dt = -20 dTH - 21 dTH_dot + 10 dTH_cmd.
    dx(6) = x(7);
    dx(7) = engine_(2, 1) * x(6) + engine_(2, 2) * x(7) + engine_input_(2, 1) * u(1);
  }

  SMC_PLANT_RK4_STEP(AircraftLongitudinal, 8, 2)

 private:
  Matrix3 engine_ = a_act();  // Throttle rows of A_ACT, B_ACT are not perturbed.
  Matrix32 engine_input_ = b_act();
  Matrix5 a_truth_ = a_lo();
  Matrix52 b_truth_ = b_lo();
  double bandwidth_ = 20.0;
  bool nominal_truth_ = true;
  double elevator_min_ = -25.0 * kDegToRad;
  double elevator_max_ = 15.0 * kDegToRad;
};

}  // namespace

SMC_REGISTER_PLANT(AircraftLongitudinal)
