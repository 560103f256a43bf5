#include <smc/base/error.h>
#include <smc/base/format.h>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <cmath>
#include <string>

#include <smc/core/integrator.h>

namespace smc {

namespace {

namespace odeint = boost::numeric::odeint;

using Stepper = odeint::runge_kutta_dopri5<Eigen::VectorXd, double, Eigen::VectorXd, double,
                                           odeint::vector_space_algebra>;

// odeint's default_error_checker, without its allocations: with vector_space_algebra its
// rel_error operation takes each Eigen vector through get_unit_value(), which returns a copy, so
// every try_step allocated three vectors. This computes the same scaled error entry by entry,
// with the same operations in the same order, and reduces it with the same algebra.norm_inf.
class ErrorChecker {
 public:
  using value_type = double;
  using algebra_type = odeint::vector_space_algebra;
  using operations_type = odeint::default_operations;

  ErrorChecker(double eps_abs = 1e-6, double eps_rel = 1e-6, double a_x = 1.0, double a_dxdt = 1.0)
      : eps_abs_(eps_abs), eps_rel_(eps_rel), a_x_(a_x), a_dxdt_(a_dxdt) {}

  /// Overwrites x_err with |x_err| / (eps_abs + eps_rel (a_x |x_old| + a_dxdt |dt| |dxdt_old|))
  /// and returns its largest entry.
  double error(algebra_type& algebra, const Eigen::VectorXd& x_old, const Eigen::VectorXd& dxdt_old,
               Eigen::VectorXd& x_err, double dt) const {
    const double a_dxdt = a_dxdt_ * std::abs(dt);
    for (Eigen::Index i = 0; i < x_err.size(); ++i) {
      x_err(i) =
          std::abs(x_err(i)) /
          (eps_abs_ + eps_rel_ * (a_x_ * std::abs(x_old(i)) + a_dxdt * std::abs(dxdt_old(i))));
    }
    return algebra.norm_inf(x_err);
  }

 private:
  double eps_abs_, eps_rel_, a_x_, a_dxdt_;
};

using Controlled = odeint::controlled_runge_kutta<Stepper, ErrorChecker>;

class Dopri5 final : public Integrator {
 public:
  Dopri5(Eigen::Index n, double rtol, double atol, double dt)
      : stepper_(ErrorChecker(atol, rtol)), x_(Eigen::VectorXd::Zero(n)), h_(dt) {
    // Size every internal buffer now, on a trivial system, so that no step allocates.
    auto still = [](const Eigen::VectorXd&, Eigen::VectorXd& dx, double) { dx.setZero(); };
    double t = 0.0;
    double h = dt;
    stepper_.try_step(still, x_, t, h);
    stepper_.reset();
  }

  void input_changed() override { stepper_.reset(); }  // The FSAL derivative is stale.

  void advance(const Plant& plant, double t0, double t1, const Eigen::VectorXd& u,
               Eigen::VectorXd& x) override {
    auto system = [&](const Eigen::VectorXd& xs, Eigen::VectorXd& dx, double t) {
      plant.derivatives(t, xs, u, dx);
    };
    double t = t0;
    int rejections = 0;
    while (t < t1) {
      const double remaining = t1 - t;
      const bool last = h_ >= remaining * (1.0 - 1e-12);
      double h = last ? remaining : h_;
      // On success try_step advances t by h and proposes the next h; on failure it shrinks h.
      if (stepper_.try_step(system, x, t, h) == odeint::success) {
        rejections = 0;
        if (last) {
          t = t1;  // Land exactly on the sample instant.
          h_ = std::max(h_, h);
        } else {
          h_ = h;
        }
      } else {
        h_ = h;
        if (++rejections > 500 || !(h_ > 1e-14 * std::max(1.0, std::abs(t1)))) {
          throw InvalidArgument("dopri5: the step size collapsed to " + format_number(h_) +
                                " s at t = " + format_number(t) +
                                "; the dynamics are stiff or non-finite: try rk4 or looser "
                                "tolerances");
        }
      }
    }
  }

 private:
  Controlled stepper_;
  Eigen::VectorXd x_;
  double h_;  // Step size proposed by the controller, carried across sample intervals.
};

}  // namespace

namespace integrator {

const IntegratorComponent& dopri5_component() {
  static const IntegratorComponent c{
      {"dopri5",
       "Dormand-Prince 5(4) with error control (Boost.Odeint), landing on every dt",
       {{"rtol", ParameterKind::kScalar, "relative tolerance > 0", "", 1e-8, {}},
        {"atol", ParameterKind::kScalar, "absolute tolerance > 0", "", 1e-10, {}}},
       ParameterSet{}},
      [](const ParameterSet& p, Eigen::Index n, double dt) -> std::unique_ptr<Integrator> {
        for (const char* name : {"rtol", "atol"}) {
          const double v = p.scalar(name);
          if (!(v > 0.0) || !std::isfinite(v)) {
            throw ParameterError("dopri5", name,
                                 std::string("must be > 0 and finite, e.g. ") +
                                     (name[0] == 'r' ? "rtol = 1e-8" : "atol = 1e-10"));
          }
        }
        return std::make_unique<Dopri5>(n, p.scalar("rtol"), p.scalar("atol"), dt);
      }};
  return c;
}

}  // namespace integrator

}  // namespace smc
