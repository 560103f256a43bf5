#include <smc/error.h>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <cmath>
#include <string>

#include "sim/integrator.h"

namespace smc::detail {

namespace {

namespace odeint = boost::numeric::odeint;

using Stepper = odeint::runge_kutta_dopri5<Eigen::VectorXd, double, Eigen::VectorXd, double,
                                           odeint::vector_space_algebra>;
using Controlled = odeint::controlled_runge_kutta<Stepper>;

class Dopri5 final : public Integrator {
 public:
  Dopri5(Eigen::Index n, double rtol, double atol, double dt)
      : stepper_(odeint::default_error_checker<double, odeint::vector_space_algebra,
                                               odeint::default_operations>(atol, rtol)),
        x_(Eigen::VectorXd::Zero(n)),
        h_(dt) {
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
          throw InvalidArgument("dopri5: the step size collapsed to " + std::to_string(h_) +
                                " s at t = " + std::to_string(t) +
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

std::unique_ptr<Integrator> make_dopri5(Eigen::Index n, double rtol, double atol, double dt) {
  return std::make_unique<Dopri5>(n, rtol, atol, dt);
}

}  // namespace smc::detail
