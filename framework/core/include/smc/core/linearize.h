#pragma once
/// @file linearize.h
/// Numerical linearization of a plant's truth model.

#include <smc/core/linear_model.h>
#include <smc/core/plant.h>
#include <Eigen/Core>

namespace smc {

/// A = ∂f/∂x and B = ∂f/∂u of plant.derivatives(t, x, u) at (x0, u0) by central differences
/// with a step h_j = ε^(1/3) · max(1, |z_j|) per coordinate (exact to rounding for a linear f).
/// Names are taken from the plant's info().
/// @throws InvalidArgument for wrong sizes, an unconfigured plant or a non-finite derivative.
SMC_API LinearModel linearize(const Plant& plant, const Eigen::VectorXd& x0,
                              const Eigen::VectorXd& u0, double t = 0.0);

}  // namespace smc
