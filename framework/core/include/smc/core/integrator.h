#pragma once
/// @file integrator.h
/// Integrators of the truth model ẋ = f(t, x, u) with u held over each step. They are one
/// family of components (component.h), one file each in framework/core/src/integrators/,
/// built for a plant of n states and the run's step dt: SimulationOptions names one with its
/// parameters, and the simulator builds it once, before the first step.

#include <smc/core/component.h>
#include <smc/core/plant.h>
#include <Eigen/Core>
#include <memory>
#include <vector>

namespace smc {

/// One integrator, owned by one run.
class Integrator {
 public:
  virtual ~Integrator() = default;

  /// Advances `x` from `t0` to exactly `t1` with `u` held. Must not allocate: every buffer is
  /// sized when the integrator is built.
  /// @throws InvalidArgument when it cannot reach t1 (dopri5: the step size collapsed).
  virtual void advance(const Plant& plant, double t0, double t1, const Eigen::VectorXd& u,
                       Eigen::VectorXd& x) = 0;

  /// The held input changed: drop anything cached from the previous one.
  virtual void input_changed() {}
};

/// An integrator as a component: built from its parameters for a plant of `n` states
/// (Eigen::Index) and the run's step `dt` (double, > 0).
using IntegratorComponent = Component<std::unique_ptr<Integrator>, Eigen::Index, double>;

/// Every integrator, sorted by name ("dopri5", "rk4").
const std::vector<IntegratorComponent>& integrators();

/// The integrator of a run that names none (SimulationOptions, [simulation] integrator).
inline constexpr const char* kDefaultIntegrator = "rk4";

}  // namespace smc
