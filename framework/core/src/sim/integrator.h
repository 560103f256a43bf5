#pragma once
// Integrators of ẋ = f(t, x, u) with u held over [t0, t1]. Internal to the simulator.

#include <smc/core/plant.h>
#include <Eigen/Core>
#include <memory>

namespace smc::detail {

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Advances x from t0 to exactly t1 with u held. Must not allocate after construction.
  virtual void advance(const Plant& plant, double t0, double t1, const Eigen::VectorXd& u,
                       Eigen::VectorXd& x) = 0;
  /// The held input changed: drop anything cached from the previous one.
  virtual void input_changed() {}
};

/// One classic RK4 step per call.
std::unique_ptr<Integrator> make_rk4(Eigen::Index n);

/// Dormand-Prince 5(4), error-controlled, landing exactly on t1.
std::unique_ptr<Integrator> make_dopri5(Eigen::Index n, double rtol, double atol, double dt);

}  // namespace smc::detail
