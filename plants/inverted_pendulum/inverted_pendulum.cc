/// @file inverted_pendulum.cc
/// The inverted pendulum on a cart (cart-pole), full nonlinear dynamics, with a force limit.
///
/// State [x, x_dot, theta, theta_dot] (m, m/s, rad, rad/s), input [F] (N), the horizontal
/// force on the cart. theta is the pole's angle from the UPRIGHT vertical, positive when the
/// pole leans towards +x, so x = 0, u = 0 is the unstable upright equilibrium and theta = pi
/// hangs down.
///
/// Model: a cart of mass M on a horizontal track with viscous friction b, carrying at a pivot
/// with viscous friction c a uniform rigid rod of mass m whose centre of mass is at distance l
/// from the pivot (rod length 2 l), so its inertia about the pivot is
/// I = J + m l^2 = (4/3) m l^2. The defaults M = 1, m = 0.1, l = 0.5, force_max = 10 are the
/// cart-pole of Barto, Sutton & Anderson (IEEE Trans. SMC 13(5), 1983); the equations are
/// Lagrange's, as in R. V. Florian, "Correct equations for the dynamics of the cart-pole
/// system" (2007), with theta from upright and signs written out:
///
///   (M + m) x_dd + m l cos(theta) theta_dd = F_a - b x_dot + m l sin(theta) theta_dot^2
///   m l cos(theta) x_dd + I theta_dd       = m g l sin(theta) - c theta_dot
///
/// with F_a = clamp(F, -force_max, force_max). Solved for the accelerations with
/// D = (M + m) I - (m l cos(theta))^2 > 0:
///
///   x_dd     = (I r1 - m l cos(theta) r2) / D
///   theta_dd = ((M + m) r2 - m l cos(theta) r1) / D
///
/// where r1, r2 are the right-hand sides above. The total mechanical energy
/// E = (M + m) x_dot^2 / 2 + m l cos(theta) x_dot theta_dot + I theta_dot^2 / 2
///     + m g l cos(theta)
/// changes only by F_a x_dot - b x_dot^2 - c theta_dot^2.
///
/// The plugin gives no linear model of its own: the framework linearizes derivatives()
/// numerically about the upright operating point.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <smc/plugin_api.h>

namespace {

// Shortest readable form of a value for messages ("-1", "0.5", "1e-07").
std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Refuses `value` of parameter `name` unless it satisfies `bound` ("> 0" or ">= 0").
void require(bool ok, const std::string& name, double value, const std::string& unit,
             const std::string& what, const std::string& bound, double fallback) {
  if (ok) return;
  throw smc::InvalidArgument(name + " = " + number(value) + " " + unit + ": the " + what +
                             " must be " + bound + "; give " + name + " " + bound + " (default " +
                             number(fallback) + ")");
}

void require_positive(const std::string& name, double value, const std::string& unit,
                      const std::string& what, double fallback) {
  require(value > 0.0, name, value, unit, what, "> 0", fallback);
}

void require_nonnegative(const std::string& name, double value, const std::string& unit,
                         const std::string& what, double fallback) {
  require(value >= 0.0, name, value, unit, what, ">= 0", fallback);
}

class InvertedPendulum final : public smc::Plant {
 protected:
  smc::PlantInfo do_info() const override {
    smc::PlantInfo info;
    info.name = "inverted_pendulum";
    info.version = "1.0.0";
    info.description =
        "Inverted pendulum on a cart (uniform rod), nonlinear, theta = 0 upright, force limit";
    info.state_names = {"x", "x_dot", "theta", "theta_dot"};
    info.state_units = {"m", "m/s", "rad", "rad/s"};
    info.input_names = {"F"};
    info.input_units = {"N"};
    info.input_min = {-force_max_};
    info.input_max = {force_max_};
    info.linear_model_is_jacobian = true;  // Its model is the linearization about upright.
    return info;
  }

  std::vector<smc::ParameterSpec> do_parameters() const override {
    using smc::ParameterKind;
    return {
        {"M", ParameterKind::kScalar, "Cart mass. Must be > 0.", "kg", kCartMass},
        {"m", ParameterKind::kScalar, "Pendulum (uniform rod) mass. Must be > 0.", "kg", kPoleMass},
        {"l", ParameterKind::kScalar,
         "Distance from the pivot to the rod's centre of mass (half the rod length). Must be > "
         "0.",
         "m", kHalfLength},
        {"g", ParameterKind::kScalar, "Gravitational acceleration. Must be > 0.", "m/s^2",
         kGravity},
        {"b", ParameterKind::kScalar,
         "Viscous friction of the cart on the track (force -b x_dot). Must be >= 0.", "N s/m",
         kCartFriction},
        {"c", ParameterKind::kScalar,
         "Viscous friction at the pivot (torque -c theta_dot). Must be >= 0.", "N m s/rad",
         kPivotFriction},
        {"force_max", ParameterKind::kScalar,
         "Force limit: the force acting on the cart is clamp(F, -force_max, force_max). Must "
         "be > 0.",
         "N", kForceMax},
    };
  }

  void do_configure(const smc::ParameterSet& p) override {
    const double cart_mass = p.scalar("M");
    const double pole_mass = p.scalar("m");
    const double half_length = p.scalar("l");
    const double gravity = p.scalar("g");
    const double cart_friction = p.scalar("b");
    const double pivot_friction = p.scalar("c");
    const double force_max = p.scalar("force_max");
    require_positive("M", cart_mass, "kg", "cart mass", kCartMass);
    require_positive("m", pole_mass, "kg", "pendulum mass", kPoleMass);
    require_positive("l", half_length, "m", "pivot-to-centre-of-mass length", kHalfLength);
    require_positive("g", gravity, "m/s^2", "gravitational acceleration", kGravity);
    require_nonnegative("b", cart_friction, "N s/m", "cart friction coefficient", kCartFriction);
    require_nonnegative("c", pivot_friction, "N m s/rad", "pivot friction coefficient",
                        kPivotFriction);
    require_positive("force_max", force_max, "N", "force limit on |F|", kForceMax);
    // Commit only once everything is valid.
    total_mass_ = cart_mass + pole_mass;
    ml_ = pole_mass * half_length;
    inertia_ = 4.0 / 3.0 * pole_mass * half_length * half_length;
    mgl_ = ml_ * gravity;
    cart_friction_ = cart_friction;
    pivot_friction_ = pivot_friction;
    force_max_ = force_max;
  }

  void do_derivatives(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    const double velocity = x(1);
    const double theta = x(2);
    const double rate = x(3);
    const double force = std::clamp(u(0), -force_max_, force_max_);
    const double s = std::sin(theta);
    const double mlc = ml_ * std::cos(theta);
    const double r1 = force - cart_friction_ * velocity + ml_ * s * rate * rate;
    const double r2 = mgl_ * s - pivot_friction_ * rate;
    const double det = total_mass_ * inertia_ - mlc * mlc;
    dx(0) = velocity;
    dx(1) = (inertia_ * r1 - mlc * r2) / det;
    dx(2) = rate;
    dx(3) = (total_mass_ * r2 - mlc * r1) / det;
  }

  SMC_PLANT_RK4_STEP(InvertedPendulum, 4, 1)

 private:
  static constexpr double kCartMass = 1.0;
  static constexpr double kPoleMass = 0.1;
  static constexpr double kHalfLength = 0.5;
  static constexpr double kGravity = 9.81;
  static constexpr double kCartFriction = 0.1;
  static constexpr double kPivotFriction = 0.0;
  static constexpr double kForceMax = 10.0;

  // Derived from the parameters by do_configure (defaults until then).
  double total_mass_ = kCartMass + kPoleMass;                           // M + m
  double ml_ = kPoleMass * kHalfLength;                                 // m l
  double inertia_ = 4.0 / 3.0 * kPoleMass * kHalfLength * kHalfLength;  // I about the pivot
  double mgl_ = kPoleMass * kHalfLength * kGravity;                     // m g l
  double cart_friction_ = kCartFriction;
  double pivot_friction_ = kPivotFriction;
  double force_max_ = kForceMax;
};

}  // namespace

SMC_REGISTER_PLANT(InvertedPendulum)
