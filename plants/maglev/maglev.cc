/// @file maglev.cc
/// Magnetic levitation of a steel ball under a current-controlled electromagnet: the classic
/// open-loop unstable sliding-mode benchmark, nonlinear, with a current limit.
///
/// State [gap, velocity] (m, m/s), input [current] (A). The gap x is the distance from the
/// electromagnet's face down to the ball, positive DOWNWARD (gravity increases x, the magnet's
/// pull decreases it); the velocity is v = dx/dt. The current amplifier is taken as fast, so the
/// input i is the coil current itself.
///
/// Model: a ball of mass m, pulled up by the magnet with the force F = k (i_a / x_eff)^2 (the
/// inverse-square law of a point-pole magnet, k lumping the coil turns, the permeability and the
/// pole area), pulled down by gravity g, with viscous air damping c (the parameters mass = m,
/// k, g, damping = c, current_max, gap_min, gap_op):
///
///   dx/dt = v
///   dv/dt = g - F / m - (c / m) v,   F = k (i_a / x_eff)^2,
///
///   i_a   = clamp(i, 0, current_max)  (the amplifier drives current one way only; the force
///                                      does not depend on its sign anyway),
///   x_eff = max(x, gap_min)           (the magnet face: closer than gap_min the force no longer
///                                      grows, so f is total and finite for every x, including
///                                      x <= 0; this is no contact model: the ball does not stop
///                                      at the face, and a run that reaches gap_min has failed).
///
/// Equilibrium: at any gap x > gap_min the ball hangs still (v = 0) at the current
///   i* = x sqrt(m g / k),
/// which must lie in (0, current_max]; so the operating gap gap_op is at most
/// current_max sqrt(k / (m g)). The operating point is x = [gap_op, 0], u = [i*(gap_op)].
/// (At i* = current_max exactly it sits on the limit: no current is left to pull the ball up
/// and the Jacobian in the current is one-sided there; keep i* inside for a usable plant.)
///
/// Linearization there (the analytic Jacobian, exact for the truth above):
///   A = [[0, 1], [2 k i*^2 / (m x^3), -c / m]] = [[0, 1], [2 g / x, -c / m]],
///   B = [[0], [-2 k i* / (m x^2)]]              = [[0], [-2 g / i*]],
/// with eigenvalues (-c/m +- sqrt((c/m)^2 + 8 g / x)) / 2: with c = 0 the pair +-sqrt(2 g / x),
/// so the ball is open-loop unstable at every gap (sqrt(2 g / x) = 49.5 rad/s at the default
/// 8 mm). A closer ball is more unstable; a farther one needs more current.
///
/// The defaults (a 68 g ball, k = 3.27e-5 N m^2/A^2, 3 A, 8 mm, hence i* = 1.14 A) are of the
/// order of a laboratory levitation rig, not the data of any particular one.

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

// `value` > 0 rounded to six significant digits DOWN (or UP), so that the printed number
// itself satisfies "<= value" (or ">= value") when it is given back.
std::string number_rounded(double value, bool up) {
  const double step = std::pow(10.0, std::floor(std::log10(value)) - 5.0);
  double k = up ? std::ceil(value / step) : std::floor(value / step);
  while (up ? std::stod(number(k * step)) < value : std::stod(number(k * step)) > value) {
    k += up ? 1.0 : -1.0;
  }
  return number(k * step);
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

class Maglev final : public smc::Plant {
 protected:
  smc::PlantInfo do_info() const override {
    smc::PlantInfo info;
    info.name = "maglev";
    info.version = "1.0.0";
    info.description =
        "Magnetic levitation ball under a current-controlled magnet, F = k (current/gap)^2, "
        "gap positive down";
    info.state_names = {"gap", "velocity"};
    info.state_units = {"m", "m/s"};
    info.input_names = {"current"};
    info.input_units = {"A"};
    info.input_min = {0.0};
    info.input_max = {current_max_};
    info.linear_model_is_jacobian = true;  // The analytic Jacobian at the operating point.
    return info;
  }

  std::vector<smc::ParameterSpec> do_parameters() const override {
    using smc::ParameterKind;
    return {
        {"mass", ParameterKind::kScalar, "Ball mass. Must be > 0.", "kg", kMass},
        {"k", ParameterKind::kScalar,
         "Magnet force constant: the force is k (i / x)^2. Must be > 0.", "N m^2/A^2", kForce},
        {"g", ParameterKind::kScalar, "Gravitational acceleration. Must be > 0.", "m/s^2",
         kGravity},
        {"damping", ParameterKind::kScalar,
         "Viscous damping of the ball (force -damping v). Must be >= 0.", "N s/m", kDamping},
        {"current_max", ParameterKind::kScalar,
         "Current limit: the current acting is clamp(i, 0, current_max). Must be > 0.", "A",
         kCurrentMax},
        {"gap_min", ParameterKind::kScalar,
         "The magnet face: at gaps below gap_min the force stays that of gap_min. Must be > 0.",
         "m", kGapMin},
        {"gap_op", ParameterKind::kScalar,
         "Operating gap, the equilibrium linearized about. Must be > gap_min, with its "
         "equilibrium current gap_op sqrt(mass g / k) <= current_max.",
         "m", kGapOp},
    };
  }

  void do_configure(const smc::ParameterSet& p) override {
    const double mass = p.scalar("mass");
    const double k = p.scalar("k");
    const double gravity = p.scalar("g");
    const double damping = p.scalar("damping");
    const double current_max = p.scalar("current_max");
    const double gap_min = p.scalar("gap_min");
    const double gap_op = p.scalar("gap_op");
    require_positive("mass", mass, "kg", "ball mass", kMass);
    require_positive("k", k, "N m^2/A^2", "magnet force constant", kForce);
    require_positive("g", gravity, "m/s^2", "gravitational acceleration", kGravity);
    require(damping >= 0.0, "damping", damping, "N s/m", "damping coefficient", ">= 0", kDamping);
    require_positive("current_max", current_max, "A", "current limit", kCurrentMax);
    require_positive("gap_min", gap_min, "m", "smallest gap (the magnet face)", kGapMin);
    require(gap_op > gap_min, "gap_op", gap_op, "m", "operating gap",
            "> gap_min = " + number(gap_min) + " m", kGapOp);
    const double current_op = gap_op * std::sqrt(mass * gravity / k);
    if (!(current_op <= current_max)) {
      const double largest = current_max * std::sqrt(k / (mass * gravity));
      std::string fix;
      if (largest > gap_min) {
        fix = "the largest feasible gap_op is current_max sqrt(k / (mass g)) = " +
              number_rounded(largest, false) +
              " m; give gap_op <= " + number_rounded(largest, false) +
              " or raise current_max to >= " + number_rounded(current_op, true) + " A";
      } else {
        fix = "no gap_op above gap_min = " + number(gap_min) +
              " m is feasible (the largest feasible gap_op, current_max sqrt(k / (mass g)), is " +
              number(largest) + " m); raise current_max to >= " + number_rounded(current_op, true) +
              " A or lower gap_min";
      }
      throw smc::InvalidArgument(
          "gap_op = " + number(gap_op) +
          " m needs the equilibrium current gap_op sqrt(mass g / k) = " + number(current_op) +
          " A, above current_max = " + number(current_max) + " A: " + fix);
    }
    // Commit only once everything is valid.
    mass_ = mass;
    k_ = k;
    gravity_ = gravity;
    damping_ = damping;
    current_max_ = current_max;
    gap_min_ = gap_min;
    gap_op_ = gap_op;
    current_op_ = current_op;
  }

  smc::OperatingPoint do_operating_point() const override {
    return {Eigen::Vector2d(gap_op_, 0.0), Eigen::VectorXd::Constant(1, current_op_)};
  }

  smc::LinearModel do_linear_model() const override {
    const double x = gap_op_;
    const double i = current_op_;
    smc::LinearModel model;
    model.A =
        Eigen::MatrixXd{{0.0, 1.0}, {2.0 * k_ * i * i / (mass_ * x * x * x), -damping_ / mass_}};
    model.B = Eigen::MatrixXd{{0.0}, {-2.0 * k_ * i / (mass_ * x * x)}};
    return model;
  }

  void do_derivatives(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    const double gap = std::max(x(0), gap_min_);
    const double current = std::clamp(u(0), 0.0, current_max_);
    const double ratio = current / gap;
    const double force = k_ * ratio * ratio;
    dx(0) = x(1);
    dx(1) = gravity_ - force / mass_ - damping_ / mass_ * x(1);
  }

  SMC_PLANT_RK4_STEP(Maglev, 2, 1)

 private:
  static constexpr double kMass = 0.068;
  static constexpr double kForce = 3.27e-5;
  static constexpr double kGravity = 9.81;
  static constexpr double kDamping = 0.0;
  static constexpr double kCurrentMax = 3.0;
  static constexpr double kGapMin = 0.001;
  static constexpr double kGapOp = 0.008;

  // The parameters as configured (defaults until then).
  double mass_ = kMass;
  double k_ = kForce;
  double gravity_ = kGravity;
  double damping_ = kDamping;
  double current_max_ = kCurrentMax;
  double gap_min_ = kGapMin;
  double gap_op_ = kGapOp;
  double current_op_ = kGapOp * std::sqrt(kMass * kGravity / kForce);  // i*(gap_op)
};

}  // namespace

SMC_REGISTER_PLANT(Maglev)
