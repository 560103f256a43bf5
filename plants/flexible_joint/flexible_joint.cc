/// @file flexible_joint.cc
/// A single-link robot arm driven through a flexible joint, with gravity (Spong 1987): the
/// classic case of a nonlinearity the input cannot cancel directly.
///
/// State [q1, q1dot, q2, q2dot] (rad, rad/s): the link angle from the downward vertical and
/// its rate, the motor angle and its rate. Input [tau] (N·m): the motor torque, limited to
/// ±tau_max. Parameters: the link inertia I, the motor inertia J, the joint stiffness K, the
/// link's mass m at its centre of mass a distance l from the joint, g, and tau_max.
///
///   I q1'' + m g l sin q1 + K (q1 − q2) = 0
///   J q2'' − K (q1 − q2) = clamp(tau, −tau_max, tau_max)
///
/// Gravity acts on the link, the torque on the motor: gravity is unmatched (it is not in the
/// range of B). The equilibrium at a link angle q1* is q2* = q1* + m g l sin(q1*) / K with the
/// torque tau* = m g l sin(q1*), feasible while m g l |sin q1*| <= tau_max.
///
/// The linear model is the analytic Jacobian at the origin (hanging down, at rest):
///   A = [[0, 1, 0, 0], [−(m g l + K) / I, 0, K / I, 0], [0, 0, 0, 1], [K / J, 0, −K / J, 0]],
///   B = [0, 0, 0, 1 / J]ᵀ.
/// A design on it sees gravity only as the stiffness m g l near the origin, so a step of the
/// link to q1* ends short by about m g l (q1* − sin q1*) / K_loop, unless the design is made
/// about the set point ([plant.trim] q1 = q1*) or has integral action.
///
/// The defaults (a 0.5 kg link with its centre at 0.6 m, K = 100 N·m/rad, tau_max = 10 N·m)
/// are of the order of a laboratory arm, not the data of any particular one.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <smc/plugin_api.h>

namespace {

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Refuses `value` of `name` unless `ok`, naming the bound and the default to give instead.
void require(bool ok, const std::string& name, double value, const std::string& unit,
             const std::string& bound, double fallback) {
  if (ok) return;
  throw smc::InvalidArgument(name + " = " + number(value) + " " + unit + " must be " + bound +
                             "; give " + name + " " + bound + " (default " + number(fallback) +
                             ")");
}

class FlexibleJoint final : public smc::Plant {
 protected:
  smc::PlantInfo do_info() const override {
    smc::PlantInfo info;
    info.name = "flexible_joint";
    info.version = "1.0.0";
    info.description = "Single-link arm through a flexible joint, with gravity on the link";
    info.state_names = {"q1", "q1dot", "q2", "q2dot"};
    info.state_units = {"rad", "rad/s", "rad", "rad/s"};
    info.input_names = {"tau"};
    info.input_units = {"N·m"};
    info.input_min = {-tau_max_};
    info.input_max = {tau_max_};
    info.linear_model_is_jacobian = true;  // The analytic Jacobian at the origin.
    return info;
  }

  std::vector<smc::ParameterSpec> do_parameters() const override {
    using smc::ParameterKind;
    return {
        {"I", ParameterKind::kScalar, "Link inertia about the joint. Must be > 0.", "kg m^2", kI},
        {"J", ParameterKind::kScalar, "Motor inertia. Must be > 0.", "kg m^2", kJ},
        {"K", ParameterKind::kScalar, "Joint stiffness. Must be > 0.", "N m/rad", kK},
        {"m", ParameterKind::kScalar, "Link mass. Must be >= 0.", "kg", kM},
        {"l", ParameterKind::kScalar, "Joint to the link's centre of mass. Must be >= 0.", "m", kL},
        {"g", ParameterKind::kScalar, "Gravitational acceleration. Must be >= 0.", "m/s^2", kG},
        {"tau_max", ParameterKind::kScalar,
         "Torque limit: the torque acting is clamp(tau, -tau_max, tau_max). Must be > 0.", "N m",
         kTauMax}};
  }

  void do_configure(const smc::ParameterSet& p) override {
    const double I = p.scalar("I"), J = p.scalar("J"), K = p.scalar("K");
    const double m = p.scalar("m"), l = p.scalar("l"), g = p.scalar("g");
    const double tau_max = p.scalar("tau_max");
    require(I > 0.0, "I", I, "kg m^2", "> 0", kI);
    require(J > 0.0, "J", J, "kg m^2", "> 0", kJ);
    require(K > 0.0, "K", K, "N m/rad", "> 0", kK);
    require(m >= 0.0, "m", m, "kg", ">= 0", kM);
    require(l >= 0.0, "l", l, "m", ">= 0", kL);
    require(g >= 0.0, "g", g, "m/s^2", ">= 0", kG);
    require(tau_max > 0.0, "tau_max", tau_max, "N m", "> 0", kTauMax);
    const double mgl = m * g * l;
    require(std::isfinite(mgl), "m", m, "kg", "such that m g l is finite", kM);
    I_ = I, J_ = J, K_ = K, mgl_ = mgl, tau_max_ = tau_max;
  }

  smc::LinearModel do_linear_model() const override {
    smc::LinearModel model;
    model.A = Eigen::MatrixXd{{0.0, 1.0, 0.0, 0.0},
                              {-(mgl_ + K_) / I_, 0.0, K_ / I_, 0.0},
                              {0.0, 0.0, 0.0, 1.0},
                              {K_ / J_, 0.0, -K_ / J_, 0.0}};
    model.B = Eigen::MatrixXd{{0.0}, {0.0}, {0.0}, {1.0 / J_}};
    return model;
  }

  void do_derivatives(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    const double tau = std::clamp(u(0), -tau_max_, tau_max_);
    const double spring = K_ * (x(0) - x(2));
    dx(0) = x(1);
    dx(1) = (-mgl_ * std::sin(x(0)) - spring) / I_;
    dx(2) = x(3);
    dx(3) = (spring + tau) / J_;
  }

  SMC_PLANT_RK4_STEP(FlexibleJoint, 4, 1)

 private:
  static constexpr double kI = 0.2, kJ = 0.05, kK = 100.0, kM = 0.5, kL = 0.6, kG = 9.81;
  static constexpr double kTauMax = 10.0;

  double I_ = kI, J_ = kJ, K_ = kK, mgl_ = kM * kG * kL, tau_max_ = kTauMax;
};

}  // namespace

SMC_REGISTER_PLANT(FlexibleJoint)
