#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <smc/core/trim.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "trim_path.h"
#include "trim_solve.h"

namespace smc {
namespace {

using trim_detail::accept;
using trim_detail::Accepted;
using trim_detail::AtLimit;
using trim_detail::continue_path;
using trim_detail::Evaluator;
using trim_detail::PathOutcome;
using trim_detail::search;
using trim_detail::Unknowns;

constexpr int kMaxEvaluations = 5000;  // Of one search from the start.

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
    throw DesignError(DesignError::Stage::kTrim,
                      where +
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

  // Else the continuation from the operating point to the fixed values (trim_path.h).
  Unknowns path{z, free, {}, {}, {}, 0.0, false};
  Eigen::VectorXd origin(n + m);
  origin << op.x, op.u;
  std::vector<double> from, to;
  for (Eigen::Index j = 0; j < n + m; ++j) {
    if (role[static_cast<std::size_t>(j)] != 1) continue;
    path.path.push_back(j);
    from.push_back(origin(j));
    to.push_back(z(j));
  }
  path.from =
      Eigen::Map<const Eigen::VectorXd>(from.data(), static_cast<Eigen::Index>(from.size()));
  path.to = Eigen::Map<const Eigen::VectorXd>(to.data(), static_cast<Eigen::Index>(to.size()));
  PathOutcome along;
  if (!found) {
    along = continue_path(evaluate, path, origin, lo, hi);
    found = std::move(along.found);
  }
  const std::string way = "from the operating point (" + describe(names, origin, path.path) +
                          ") toward the fixed values (" + describe(names, z, path.path) + ")";
  const std::optional<AtLimit>& at_limit = along.at_limit;
  if (!found && at_limit) {
    const auto k = static_cast<std::size_t>(at_limit->input);
    const std::string name = "'" + info.input_names[k] + "'";
    const std::string unit =
        info.input_units.empty() || info.input_units[k] == "-" ? "" : " " + info.input_units[k];
    const std::string limit = format_number(at_limit->limit) + unit;
    std::string message =
        where + ": the equilibrium needs " +
        (at_limit->need
             ? "about " + name + " = " + format_number(*at_limit->need, 3) + unit +
                   ", outside its limits " + limits_text(lo(at_limit->input), hi(at_limit->input))
             : "input " + name + " past its limit " + limit) +
        ": more than the actuator can give. Continuing " + way + ", the equilibrium reaches " +
        name + " = " + limit + " at " + describe(names, at_limit->point.z, path.path) + " (" +
        format_number(100.0 * at_limit->s, 3) +
        "% of the way; max |f| = " + format_number(at_limit->point.residual_norm, 3) +
        "), and none was found past it, where the plant clamps " + name;
    if (at_limit->need) {
      message += " (so the need is extrapolated along the equilibria found, to second order)";
    }
    throw DesignError(DesignError::Stage::kTrim,
                      message + "; fix other values or widen the limits");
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
    if (!along.started) {
      message += "; a continuation " + way + " could not start: no equilibrium was found there";
    } else if (along.reached < 1.0) {
      message += "; continuing " + way + ", equilibria were found only up to " +
                 describe(names, along.reached_z, path.path) + " (" +
                 format_number(100.0 * along.reached, 3) + "% of the way)";
    }
    if (evaluate.failures > 0) {
      message += "; the plant's derivatives failed at " + plural(evaluate.failures, "trial point") +
                 " (first: " + evaluate.first_failure + " at " +
                 describe(names, evaluate.first_failure_z) + ")";
    }
    throw DesignError(DesignError::Stage::kTrim, message + hint);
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
      throw DesignError(
          DesignError::Stage::kTrim,
          where + ": the equilibrium needs input '" + info.input_names[k] +
              "' = " + format_number(u) + unit + ", outside its limits " +
              limits_text(lo(i), hi(i)) + " (max |f| = " + format_number(result.residual_norm, 3) +
              "): more than the actuator can give; fix other values or widen the limits");
    }
  }
  return result;
}

}  // namespace smc
