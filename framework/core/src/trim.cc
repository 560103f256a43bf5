#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <smc/core/trim.h>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <optional>

#include "trim_solve.h"

namespace smc {
namespace {

using trim_detail::accept;
using trim_detail::Accepted;
using trim_detail::Evaluator;
using trim_detail::search;
using trim_detail::Unknowns;

constexpr int kMaxEvaluations = 5000;          // Of one search from the start.
constexpr int kStepEvaluations = 500;          // Of one search along the path.
constexpr double kStep = 0.25;                 // The longest step along the path, of the way.
constexpr double kSmallestStep = 1.0 / 256.0;  // Continuation stalls below it.

std::string describe(const std::vector<std::string>& names, const Eigen::VectorXd& z,
                     const std::vector<Eigen::Index>& only = {}) {
  std::vector<std::string> items;
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    if (!only.empty() && std::find(only.begin(), only.end(), j) == only.end()) continue;
    items.push_back(names[static_cast<std::size_t>(j)] + " = " + format_number(z(j)));
  }
  return join(items);
}

std::string limits_text(double lo, double hi) {
  return "[" + format_number(lo) + ", " + format_number(hi) + "]";
}

// The furthest equilibrium found along the path, at s of the way.
struct Walk {
  double s = 0.0;
  Accepted last;
};

// Continuation: from the equilibrium `from` at s, steps toward s = 1 of at most kStep, each
// search warm-started from the last equilibrium; a failed step is halved, down to kSmallestStep.
Walk walk(Evaluator& evaluate, Unknowns unknowns, Accepted from, double s) {
  Walk w{s, std::move(from)};
  double step = kStep;
  Eigen::VectorXd z;
  while (w.s < 1.0 && step >= kSmallestStep) {
    unknowns.s = std::min(1.0, w.s + step);
    unknowns.full(search(evaluate, unknowns, unknowns.unknowns(w.last.z), 100.0, kStepEvaluations),
                  z);
    if (std::optional<Accepted> a = accept(evaluate, z)) {
      w.s = unknowns.s;
      w.last = std::move(*a);
      step = std::min(kStep, 2.0 * step);
    } else {
      step /= 2.0;
    }
  }
  return w;
}

// An equilibrium on the path with a free input at one of its limits.
struct AtLimit {
  Eigen::Index input = 0;  // Of the inputs.
  double limit = 0.0;
  bool upper = true;
  double s = 0.0;
  Accepted point;
};

// Where the walk stalled: the free inputs, in order, that the path's tangent drives toward a
// finite limit; for each, the point of the path where it reaches that limit (s free, the input
// held there), if it is an accepted equilibrium with s in [0, 1].
std::optional<AtLimit> limit_reached(Evaluator& evaluate, const Unknowns& path, const Walk& w,
                                     Eigen::Index n, const Eigen::VectorXd& lo,
                                     const Eigen::VectorXd& hi) {
  const Eigen::MatrixXd& jacobian = w.last.jacobian;
  Eigen::MatrixXd jw(n, n);
  for (std::size_t i = 0; i < path.free.size(); ++i)
    jw.col(static_cast<Eigen::Index>(i)) = jacobian.col(path.free[i]);
  Eigen::VectorXd ds = Eigen::VectorXd::Zero(n);  // ∂f/∂s.
  for (std::size_t k = 0; k < path.path.size(); ++k) {
    const auto e = static_cast<Eigen::Index>(k);
    ds += jacobian.col(path.path[k]) * (path.to(e) - path.from(e));
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(jw);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::VectorXd tangent = -lu.solve(ds);  // dw/ds along the equilibria.
  Eigen::VectorXd z;
  for (std::size_t i = 0; i < path.free.size(); ++i) {
    const Eigen::Index j = path.free[i];
    const double rate = tangent(static_cast<Eigen::Index>(i));
    if (j < n || rate == 0.0 || !std::isfinite(rate)) continue;
    AtLimit at{j - n, rate > 0.0 ? hi(j - n) : lo(j - n), rate > 0.0, 0.0, {}};
    if (!std::isfinite(at.limit)) continue;
    Unknowns held = path;
    held.base = w.last.z;
    held.base(j) = at.limit;
    held.free.erase(held.free.begin() + static_cast<std::ptrdiff_t>(i));
    held.s_free = true;
    held.s = w.s;
    const Eigen::VectorXd found =
        search(evaluate, held, held.unknowns(w.last.z), 100.0, kStepEvaluations);
    at.s = held.s_at(found);
    if (!(at.s >= 0.0 && at.s <= 1.0)) continue;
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

// Free values within 1e-9 of zero (relative to the point's largest) set to 0 where the point
// stays accepted: a trimmed 0 is printed as 0, not as the solver's last rounding.
Accepted zeros_snapped(Evaluator& evaluate, Accepted a, const std::vector<Eigen::Index>& free) {
  const double tiny = 1e-9 * std::max(1.0, a.z.cwiseAbs().maxCoeff());
  std::vector<Eigen::Index> near;
  for (const Eigen::Index j : free)
    if (a.z(j) != 0.0 && std::abs(a.z(j)) <= tiny) near.push_back(j);
  if (near.empty()) return a;
  Eigen::VectorXd z = a.z;
  for (const Eigen::Index j : near) z(j) = 0.0;
  if (std::optional<Accepted> all = accept(evaluate, z)) return std::move(*all);
  for (const Eigen::Index j : near) {
    z = a.z;
    z(j) = 0.0;
    if (std::optional<Accepted> one = accept(evaluate, z)) a = std::move(*one);
  }
  return a;
}

}  // namespace

TrimResult trim(const Plant& plant, const TrimSpec& spec, double t) {
  if (!plant.configured()) {
    throw InvalidArgument("trim: the plant is not configured; call configure() first");
  }
  const PlantInfo info = plant.info();
  const std::string where = "trim of plant '" + info.name + "'";
  if (!std::isfinite(t)) throw InvalidArgument(where + ": the time t is not finite");
  const auto n = static_cast<Eigen::Index>(info.state_names.size());
  const auto m = static_cast<Eigen::Index>(info.input_names.size());
  std::vector<std::string> names = info.state_names;
  names.insert(names.end(), info.input_names.begin(), info.input_names.end());

  // Names, duplicates and values.
  std::vector<int> role(names.size(), 0);  // 0 free, 1 fixed, 2 start.
  OperatingPoint op = plant.operating_point();
  Eigen::VectorXd z(n + m);
  z << op.x, op.u;
  const auto take = [&](const std::vector<std::pair<std::string, double>>& entries, int as,
                        const std::string& list) {
    for (const auto& [name, value] : entries) {
      const auto found = position_of(names, name);
      if (!found) {
        throw InvalidArgument(where + ": " + list + " name '" + name +
                              "' is neither a state nor an input" + did_you_mean(name, names) +
                              "; the states are: " + join(info.state_names) +
                              "; the inputs are: " + join(info.input_names));
      }
      const std::size_t j = *found;
      if (role[j] == as) {
        throw InvalidArgument(where + ": '" + name + "' is given twice in " + list +
                              "; give it once");
      }
      if (role[j] != 0) {
        throw InvalidArgument(where + ": '" + name +
                              "' is both fixed and in start; a fixed value is not a guess: give "
                              "it in one of them");
      }
      if (!std::isfinite(value)) {
        throw InvalidArgument(where + ": " + list + " value of '" + name + "' is not finite");
      }
      role[j] = as;
      z(static_cast<Eigen::Index>(j)) = value;
    }
  };
  take(spec.fixed, 1, "fixed");
  take(spec.start, 2, "start");

  // Count: n equations, so n unknowns.
  const auto fixed = static_cast<Eigen::Index>(spec.fixed.size());
  if (fixed != m) {
    const Eigen::Index diff = fixed < m ? m - fixed : fixed - m;
    throw InvalidArgument(
        "trim fixes " + std::to_string(fixed) + " of " + std::to_string(n + m) +
        " unknowns, leaving " + std::to_string(n + m - fixed) + " for " + plural(n, "equation") +
        ": a trim of plant '" + info.name + "' has " + plural(n, "equation") +
        " f(x, u) = 0 (one per state), so it must fix exactly " + std::to_string(m) + " of the " +
        std::to_string(n + m) + " states and inputs (" +
        (fixed < m ? "fix " + std::to_string(diff) + " more" : "free " + std::to_string(diff)) +
        ")");
  }

  // Fixed inputs within the limits.
  const double inf = std::numeric_limits<double>::infinity();
  const auto lower = [&](Eigen::Index i) {
    return info.input_min.empty() ? -inf : info.input_min[static_cast<std::size_t>(i)];
  };
  const auto upper = [&](Eigen::Index i) {
    return info.input_max.empty() ? inf : info.input_max[static_cast<std::size_t>(i)];
  };
  for (Eigen::Index i = 0; i < m; ++i) {
    const double u = z(n + i);
    if (role[static_cast<std::size_t>(n + i)] == 1 && (u < lower(i) || u > upper(i))) {
      throw InvalidArgument(
          where + ": fixed input '" + info.input_names[static_cast<std::size_t>(i)] +
          "' = " + format_number(u) + " is outside its limits " + limits_text(lower(i), upper(i)));
    }
  }

  std::vector<Eigen::Index> free;
  TrimResult result;
  for (Eigen::Index j = 0; j < n + m; ++j) {
    if (role[static_cast<std::size_t>(j)] != 1) {
      free.push_back(j);
      result.free.push_back(names[static_cast<std::size_t>(j)]);
    }
  }
  std::vector<std::string> fixed_items;
  for (const auto& [name, value] : spec.fixed)
    fixed_items.push_back(name + " = " + format_number(value));
  const std::string hint =
      "; give [plant.trim.start] guesses closer to the equilibrium, or check "
      "that the fixed values (" +
      join(fixed_items) + ") are reachable";

  Evaluator evaluate(plant, t);
  evaluate.track = true;  // The smallest residual of the searches from the start, for a refusal.
  Eigen::VectorXd f(n);
  if (!evaluate(z, f)) {
    throw DesignError(where +
                      ": no equilibrium was found: the plant's derivatives fail at the "
                      "start point (" +
                      describe(names, z) + "): " + evaluate.first_failure + hint);
  }
  Eigen::VectorXd lo(m), hi(m);
  for (Eigen::Index i = 0; i < m; ++i) lo(i) = lower(i), hi(i) = upper(i);

  // Levenberg-Marquardt on the free unknowns from the start. MINPACK's first step (factor 100)
  // can land where an input saturates and f is flat: then start again with shorter first steps.
  const Unknowns direct{z, free, {}, {}, {}, 1.0, false};
  std::optional<Accepted> found;
  Eigen::VectorXd last(n + m);
  for (const double factor : {100.0, 1.0, 0.01}) {
    evaluate.track = true;
    direct.full(search(evaluate, direct, direct.unknowns(z), factor, kMaxEvaluations), last);
    evaluate.track = false;  // The acceptance test differences the fixed values too.
    const std::optional<Eigen::VectorXd> best = evaluate.best_z;
    found = accept(evaluate, last);
    if (!found && best && *best != last) found = accept(evaluate, *best);
    if (found) break;
  }

  // Continuation from the operating point, the fixed values moved toward theirs: the equilibria
  // along the way warm-start each other. Where it stalls with a free input at its limit, the
  // equilibrium at the limit is solved for, and the plant continued past it linearly in that
  // input: an equilibrium within the limits found that way is accepted, one beyond them is
  // the actuator's shortfall.
  std::string path_note;
  std::optional<AtLimit> at_limit;
  std::optional<Accepted> beyond;
  Unknowns path{z, free, {}, {}, {}, 0.0, false};
  Eigen::VectorXd origin_z(n + m);
  origin_z << op.x, op.u;
  if (!found) {
    std::vector<double> from, to;
    for (Eigen::Index j = 0; j < n + m; ++j) {
      if (role[static_cast<std::size_t>(j)] != 1) continue;
      path.path.push_back(j);
      from.push_back(origin_z(j));
      to.push_back(z(j));
    }
    path.from =
        Eigen::Map<const Eigen::VectorXd>(from.data(), static_cast<Eigen::Index>(from.size()));
    path.to = Eigen::Map<const Eigen::VectorXd>(to.data(), static_cast<Eigen::Index>(to.size()));
    std::optional<Accepted> origin = accept(evaluate, origin_z);
    if (!origin) {
      Eigen::VectorXd zs(n + m);
      path.full(search(evaluate, path, path.unknowns(origin_z), 100.0, kStepEvaluations), zs);
      origin = accept(evaluate, zs);
    }
    const std::string from_text =
        "from the operating point (" + describe(names, origin_z, path.path) + ")";
    if (!origin) {
      path_note =
          "; a continuation " + from_text + " could not start: no equilibrium was found there";
    } else {
      const Walk w = walk(evaluate, path, std::move(*origin), 0.0);
      if (w.s == 1.0) {
        found = w.last;
      } else {
        path_note = "; continuing " + from_text +
                    " toward the fixed values found equilibria only up to " +
                    describe(names, w.last.z, path.path) + " (" + format_number(100.0 * w.s, 3) +
                    "% of the way)";
        at_limit = limit_reached(evaluate, path, w, n, lo, hi);
      }
    }
    if (at_limit) {
      if (const std::optional<Eigen::VectorXd> slope = inside_slope(evaluate, *at_limit, n)) {
        evaluate.extend(at_limit->input, at_limit->limit, at_limit->upper, *slope);
        if (std::optional<Accepted> there = accept(evaluate, at_limit->point.z)) {
          Walk past = walk(evaluate, path, std::move(*there), at_limit->s);
          if (past.s == 1.0) beyond = std::move(past.last);
        }
        evaluate.unextend();
      }
      // Within the limits the continuation is idle: an equilibrium of the plant itself.
      const double u = beyond ? beyond->z(n + at_limit->input) : 0.0;
      if (beyond && u >= lo(at_limit->input) && u <= hi(at_limit->input)) {
        found = accept(evaluate, beyond->z);
        if (found) at_limit.reset();
        beyond.reset();
      }
    }
  }

  if (!found && at_limit) {
    const auto k = static_cast<std::size_t>(at_limit->input);
    const std::string name = "'" + info.input_names[k] + "'";
    const std::string unit =
        info.input_units.empty() || info.input_units[k] == "-" ? "" : " " + info.input_units[k];
    const std::string limit = format_number(at_limit->limit) + unit;
    std::string message =
        where + ": " +
        (beyond
             ? "the equilibrium needs input " + name + " = " +
                   format_number(beyond->z(n + at_limit->input)) + unit + ", outside its limits " +
                   limits_text(lo(at_limit->input), hi(at_limit->input)) +
                   ": more than the actuator can give"
             : "the equilibrium likely needs input " + name + " past its limit " + limit +
                   ": more than the actuator can give") +
        ". Continuing from the operating point (" + describe(names, origin_z, path.path) +
        ") toward the fixed values, the equilibrium reaches " + name + " = " + limit + " at " +
        describe(names, at_limit->point.z, path.path) + " (" +
        format_number(100.0 * at_limit->s, 3) +
        "% of the way; max |f| = " + format_number(at_limit->point.residual_norm, 3) +
        "), and past it the plant clamps " + name;
    message +=
        beyond ? ": the need was solved for with the plant continued linearly in " + name +
                     " past the limit (max |f| = " + format_number(beyond->residual_norm, 3) + ")"
               : ", and no equilibrium was found beyond it";
    throw DesignError(message + "; fix other values or widen the limits");
  }
  if (!found) {
    std::string message = where +
                          ": no equilibrium was found: the smallest residual reached is "
                          "max |f_i| = " +
                          format_number(evaluate.best_norm) + " (the equation of state '" +
                          info.state_names[static_cast<std::size_t>(evaluate.best_row)] + "') at " +
                          describe(names, *evaluate.best_z) + ", after " +
                          plural(evaluate.count, "evaluation") + " of the plant";
    for (Eigen::Index i = 0; i < m; ++i) {
      const double u = (*evaluate.best_z)(n + i);
      if (role[static_cast<std::size_t>(n + i)] != 1 && (u < lo(i) || u > hi(i))) {
        message += "; input '" + info.input_names[static_cast<std::size_t>(i)] +
                   "' = " + format_number(u) + " is outside its limits " +
                   limits_text(lo(i), hi(i)) + " there (a plant that clamps it is flat in it)";
      }
    }
    message += path_note;
    if (evaluate.failures > 0) {
      message += "; the plant's derivatives failed at " + plural(evaluate.failures, "trial point") +
                 " (first: " + evaluate.first_failure + " at " +
                 describe(names, evaluate.first_failure_z) + ")";
    }
    throw DesignError(message + hint);
  }

  const Accepted a = zeros_snapped(evaluate, std::move(*found), free);
  result.point = {a.z.head(n), a.z.tail(m)};
  result.residual = a.residual;
  result.residual_norm = a.residual_norm;
  result.tolerance = a.tolerance;
  result.iterations = evaluate.count;

  // Free inputs within the limits.
  for (Eigen::Index i = 0; i < m; ++i) {
    const double u = result.point.u(i);
    if (u < lo(i) || u > hi(i)) {
      const auto k = static_cast<std::size_t>(i);
      const std::string unit =
          info.input_units.empty() || info.input_units[k] == "-" ? "" : " " + info.input_units[k];
      throw DesignError(where + ": the equilibrium needs input '" + info.input_names[k] +
                        "' = " + format_number(u) + unit + ", outside its limits " +
                        limits_text(lo(i), hi(i)) +
                        " (max |f| = " + format_number(result.residual_norm, 3) +
                        "): more than the actuator can give; fix other values or widen the limits");
    }
  }
  return result;
}

}  // namespace smc
