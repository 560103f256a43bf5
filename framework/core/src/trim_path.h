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
};

// What the continuation found.
struct PathOutcome {
  bool started = false;           // An equilibrium was found at the operating point's values.
  double reached = 0.0;           // The furthest s with an equilibrium found.
  Eigen::VectorXd reached_z;      // And that equilibrium.
  std::optional<Accepted> found;  // The equilibrium at s = 1, within the input limits or not.
  // Where the path stalled at a free input's limit: the equilibrium there, and (when found) the
  // one at s = 1 with the plant continued linearly in that input past the limit, which is
  // then outside the limits.
  std::optional<AtLimit> at_limit;
  std::optional<Accepted> beyond;
};

// `path` holds the fixed coordinates on the way from `path.from` (the operating point's values)
// to `path.to` (the fixed values), its free ones solved for. The equilibrium at s = 0 is searched
// from `origin` (the operating point); then steps toward s = 1 of at most 1/4, each search
// warm-started from the last equilibrium, a failed step halved (down to 1/256). Where it stalls
// with a free input driven toward a finite limit, the point where it reaches the limit is
// solved for (the input held there, s free), and from it the path is continued with the plant
// continued linearly in that input past the limit (∂f/∂u from inside): an equilibrium within
// the limits found that way is `found`, one outside them is `beyond`. Deterministic.
PathOutcome continue_path(Evaluator& evaluate, Unknowns path, const Eigen::VectorXd& origin,
                          const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);

}  // namespace smc::trim_detail
