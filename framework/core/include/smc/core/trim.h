#pragma once
/// @file trim.h
/// Trim (equilibrium) points of a plant's truth model: f(t, x*, u*) = 0 with some states and
/// inputs fixed and the rest solved for.

#include <smc/core/plant.h>
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace smc {

/// What a trim fixes; every other state and input is free.
struct TrimSpec {
  /// State or input name -> value. Exactly m of the n + m states and inputs must be fixed, so
  /// that the n unknowns left match the n equations f(t, x, u) = 0.
  std::vector<std::pair<std::string, double>> fixed;
  /// Initial guess of free unknowns (state or input names); others start at the plant's
  /// operating_point().
  std::vector<std::pair<std::string, double>> start;
};

/// An accepted trim point and how well it satisfies f = 0.
struct TrimResult {
  OperatingPoint point;        ///< (x*, u*), full vectors, fixed values included.
  Eigen::VectorXd residual;    ///< f(t, x*, u*).
  double residual_norm = 0.0;  ///< max_i |f_i(t, x*, u*)|.
  /// The largest per-equation bound 1e-9 · (1 + scale_i), scale_i = Σ_j |∂f_i/∂z_j| |z_j| over
  /// all states and inputs z (fixed included) at the solution: the size of the terms that cancel
  /// in f_i. Every |f_i| was within its own bound, so residual_norm <= tolerance.
  double tolerance = 0.0;
  /// Evaluations of the plant's derivatives the trim made: the solvers' trial points and the
  /// central differences of their Jacobians, the continuation and the acceptance checks
  /// included.
  int iterations = 0;
  std::vector<std::string> free;  ///< Names of the unknowns solved for, states first then inputs.
};

/// Finds (x*, u*) with f(t, x*, u*) = 0, the values of `spec.fixed` held exactly, by
/// Levenberg-Marquardt (Eigen's MINPACK port, unknowns scaled by the norms of the Jacobian's
/// columns, Jacobian by central differences with step ε^(1/3) · max(1, |z_j|)):
/// - first from the start (the guesses, else the operating point), again with shorter first
///   steps if that fails;
/// - else by continuation from the plant's operating point: the fixed values moved from the
///   operating point's toward theirs in steps of at most 1/4 of the way (halved on failure,
///   down to 1/256), each search warm-started from the last equilibrium.
/// A trial point where the plant's derivatives throw or are not finite is rejected (the step
/// shrinks); such an exception never leaves trim(). The point is accepted when
/// |f_i| <= 1e-9 · (1 + scale_i) for every i (see TrimResult::tolerance); a free value within
/// 1e-9 (relative to the largest) of 0 is then set to 0 where the point stays accepted.
/// Deterministic: the same plant and spec give the same result.
/// @throws InvalidArgument if the plant is unconfigured or t is not finite; a fixed or start
///         name is neither a state nor an input (the message names the nearest valid name, if
///         any, and lists the valid ones); a name is given twice or both fixed and in start; a
///         value is not finite; the number fixed is not m (the message says how many to fix or
///         free); a fixed input is outside the plant's input limits.
/// @throws DesignError (stage kTrim) when no equilibrium was found (the message gives the smallest
///         residual reached from the start, the state whose equation it is, the point where it was
///         reached, how far the continuation got, and a hint), including when the plant's
///         derivatives fail at the start point; when a free input of the equilibrium is outside its
///         limits (naming the input, value, limits and residual); or when the continuation stalls
///         where an equilibrium has a free input at its limit, past which the plant clamps it
///         (naming the input, the limit, where the equilibrium reaches it with its residual, and
///         the need at the fixed values extrapolated along the equilibria found). Only that last
///         case, with an equilibrium at the limit found, blames the actuator.
TrimResult trim(const Plant& plant, const TrimSpec& spec, double t = 0.0);

}  // namespace smc
