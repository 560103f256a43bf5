#include "trim_path.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace smc::trim_detail {
namespace {

constexpr int kStepEvaluations = 500;          // Of one search along the path.
constexpr double kStep = 0.25;                 // The longest step along the path, of the way.
constexpr double kSmallestStep = 1.0 / 256.0;  // Continuation stalls below it.

// The furthest equilibrium found along the path, at s of the way, and the points before it.
struct Walk {
  double s = 0.0;
  Accepted last;
  std::vector<std::pair<double, Eigen::VectorXd>> before;  // (s, z), in order.
};

// Continuation: from the equilibrium `from` at s, steps toward s = 1 of at most kStep, each
// search warm-started from the last equilibrium; a failed step is halved, down to kSmallestStep.
Walk walk(Evaluator& evaluate, Unknowns unknowns, Accepted from, double s) {
  Walk w{s, std::move(from), {}};
  double step = kStep;
  Eigen::VectorXd z;
  while (w.s < 1.0 && step >= kSmallestStep) {
    unknowns.s = std::min(1.0, w.s + step);
    unknowns.full(search(evaluate, unknowns, unknowns.unknowns(w.last.z), 100.0, kStepEvaluations),
                  z);
    if (std::optional<Accepted> a = accept(evaluate, z)) {
      w.before.emplace_back(w.s, w.last.z);
      w.s = unknowns.s;
      w.last = std::move(*a);
      step = std::min(kStep, 2.0 * step);
    } else {
      step /= 2.0;
    }
  }
  return w;
}

// dw/ds along the equilibria of the path (w its free coordinates), from ∂f/∂z at one of them:
// ∂f/∂w dw/ds = −∂f/∂s. None where ∂f/∂w is singular.
std::optional<Eigen::VectorXd> path_tangent(const Eigen::MatrixXd& jacobian, const Unknowns& path,
                                            Eigen::Index n) {
  Eigen::MatrixXd jw(n, n);
  for (std::size_t i = 0; i < path.free.size(); ++i)
    jw.col(static_cast<Eigen::Index>(i)) = jacobian.col(path.free[i]);
  Eigen::VectorXd ds = Eigen::VectorXd::Zero(n);
  for (std::size_t k = 0; k < path.path.size(); ++k) {
    const auto e = static_cast<Eigen::Index>(k);
    ds += jacobian.col(path.path[k]) * (path.to(e) - path.from(e));
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(jw);
  if (!lu.isInvertible()) return std::nullopt;
  return Eigen::VectorXd(-lu.solve(ds));
}

// Where the walk stalled: the free inputs, in order, that the path's tangent drives toward a
// finite limit; for each, the point of the path where it reaches that limit (s free, the input
// held there), if it is an accepted equilibrium with s in [0, 1].
std::optional<AtLimit> limit_reached(Evaluator& evaluate, const Unknowns& path, const Walk& w,
                                     Eigen::Index n, const Eigen::VectorXd& lo,
                                     const Eigen::VectorXd& hi) {
  const std::optional<Eigen::VectorXd> tangent = path_tangent(w.last.jacobian, path, n);
  if (!tangent) return std::nullopt;
  Eigen::VectorXd z;
  for (std::size_t i = 0; i < path.free.size(); ++i) {
    const Eigen::Index j = path.free[i];
    const double rate = (*tangent)(static_cast<Eigen::Index>(i));
    if (j < n || rate == 0.0 || !std::isfinite(rate)) continue;
    AtLimit at{j - n, rate > 0.0 ? hi(j - n) : lo(j - n), rate > 0.0, 0.0, {}, std::nullopt};
    const double u = w.last.z(j);
    if (!std::isfinite(at.limit) || u < lo(j - n) || u > hi(j - n)) continue;
    Unknowns held = path;
    held.base = w.last.z;
    held.base(j) = at.limit;
    held.free.erase(held.free.begin() + static_cast<std::ptrdiff_t>(i));
    held.s_free = true;
    held.s = w.s;
    const Eigen::VectorXd found =
        search(evaluate, held, held.unknowns(w.last.z), 100.0, kStepEvaluations);
    at.s = held.s_at(found);
    // Past the last equilibrium (within rounding), and before the fixed values.
    if (!(at.s >= w.s - 1e-9 && at.s <= 1.0)) continue;
    held.full(found, z);
    if (std::optional<Accepted> a = accept(evaluate, z)) {
      at.point = std::move(*a);
      return at;
    }
  }
  return std::nullopt;
}

// ∂f/∂u of input `at.input` at the limit point, one-sided from inside the limit.
std::optional<Eigen::VectorXd> inside_slope(Evaluator& evaluate, const AtLimit& at,
                                            Eigen::Index n) {
  const Eigen::Index k = n + at.input;
  const double h =
      std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(at.limit));
  Eigen::VectorXd z = at.point.z;
  z(k) = at.upper ? at.limit - h : at.limit + h;
  Eigen::VectorXd f;
  if (!evaluate(z, f)) return std::nullopt;
  return Eigen::VectorXd((at.upper ? at.point.residual - f : f - at.point.residual) / h);
}

// The input at s = 1 extrapolated along the equilibria: the quadratic in s with the value and
// slope of the limit point (the tangent there with ∂f/∂u from inside the limit) through the
// equilibrium about 0.1 before it (or the first). None unless it lies past the limit.
std::optional<double> extrapolated_need(Evaluator& evaluate, const Unknowns& path, const Walk& w,
                                        const AtLimit& at, Eigen::Index n) {
  const std::optional<Eigen::VectorXd> slope = inside_slope(evaluate, at, n);
  if (!slope) return std::nullopt;
  Eigen::MatrixXd jacobian = at.point.jacobian;
  jacobian.col(n + at.input) = *slope;
  const std::optional<Eigen::VectorXd> tangent = path_tangent(jacobian, path, n);
  if (!tangent) return std::nullopt;
  const auto k = static_cast<Eigen::Index>(
      std::find(path.free.begin(), path.free.end(), n + at.input) - path.free.begin());
  const double rate = (*tangent)(k);
  std::vector<std::pair<double, Eigen::VectorXd>> points = w.before;
  points.emplace_back(w.s, w.last.z);
  std::pair<double, Eigen::VectorXd> earlier = points.front();
  for (const auto& p : points)
    if (p.first <= at.s - 0.1) earlier = p;
  const double d = earlier.first - at.s;
  if (!(d < 0.0)) return std::nullopt;
  const double curvature = (earlier.second(n + at.input) - at.limit - rate * d) / (d * d);
  const double rest = 1.0 - at.s;
  const double need = at.limit + rate * rest + curvature * rest * rest;
  if (!std::isfinite(need) || (at.upper ? need <= at.limit : need >= at.limit)) return std::nullopt;
  return need;
}

}  // namespace

PathOutcome continue_path(Evaluator& evaluate, Unknowns path, const Eigen::VectorXd& origin,
                          const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  PathOutcome out;
  const Eigen::Index n = static_cast<Eigen::Index>(path.free.size());
  path.s = 0.0;
  std::optional<Accepted> start = accept(evaluate, origin);
  if (!start) {
    Eigen::VectorXd z(origin.size());
    path.full(search(evaluate, path, path.unknowns(origin), 100.0, kStepEvaluations), z);
    start = accept(evaluate, z);
  }
  if (!start) return out;
  out.started = true;
  const Walk w = walk(evaluate, path, std::move(*start), 0.0);
  out.reached = w.s;
  out.reached_z = w.last.z;
  if (w.s == 1.0) {
    out.found = w.last;
    return out;
  }
  out.at_limit = limit_reached(evaluate, path, w, n, lo, hi);
  if (out.at_limit) out.at_limit->need = extrapolated_need(evaluate, path, w, *out.at_limit, n);
  return out;
}

}  // namespace smc::trim_detail
