#pragma once
// Internal to trim.cc: the continuation from the plant's operating point to the trim's fixed
// values, for when the search from the start fails.

#include <Eigen/Core>
#include <optional>

#include "trim_solve.h"

namespace smc::trim_detail {

// An equilibrium on the path with a free input at one of its limits.
struct AtLimit {
  Eigen::Index input = 0;  // Of the inputs.
  double limit = 0.0;
  bool upper = true;
  double s = 0.0;  // Of the way.
  Accepted point;
  // The input the fixed values need, extrapolated along the path's equilibria (see
  // continue_path), when that lies past the limit.
  std::optional<double> need;
};

// What the continuation found.
struct PathOutcome {
  bool started = false;             // An equilibrium was found at the operating point's values.
  double reached = 0.0;             // The furthest s with an equilibrium found.
  Eigen::VectorXd reached_z;        // And that equilibrium.
  std::optional<Accepted> found;    // The equilibrium at s = 1, within the input limits or not.
  std::optional<AtLimit> at_limit;  // Where the path stalled at a free input's limit.
};

// `path` holds the fixed coordinates on the way from `path.from` (the operating point's values)
// to `path.to` (the fixed values), its free ones solved for. The equilibrium at s = 0 is searched
// from `origin` (the operating point); then steps toward s = 1 of at most 1/4, each search
// warm-started from the last equilibrium, a failed step halved (down to 1/256). Where it stalls
// with a free input driven toward a finite limit (by the path's tangent), the point where it
// reaches the limit is solved for (the input held there, s free): an accepted equilibrium past
// the last one found is `at_limit`. A plant that clamps the input says nothing of what it would
// need past the limit, so the need at s = 1 is extrapolated along the path: the quadratic in s
// with the input's value and slope at the limit point (the tangent with ∂f/∂u from inside the
// limit) through the equilibrium about 0.1 of the way before it: exact where the need is
// quadratic in s (the maglev's current in its gap), close for a smooth one. Deterministic.
PathOutcome continue_path(Evaluator& evaluate, Unknowns path, const Eigen::VectorXd& origin,
                          const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);

}  // namespace smc::trim_detail
