#pragma once
/// @file optimize.h
/// Constrained minimization on the unit box [0, 1]^n with NLopt: a global stage, then a local
/// polish from the best point found. The best point is kept here, not taken from NLopt:
/// COBYLA (2.7, and later with nonlinear constraints) may return its last point rather than
/// its best, or report success while infeasible.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace smc::study {

/// What a point is worth: the objective, and constraint values that are ≤ 0 where satisfied.
struct PointValue {
  double objective = 0.0;
  std::vector<double> constraints;
};

/// Evaluates a point of [0, 1]^n. A non-finite value or an exception is not passed to NLopt:
/// the point is scored kPenalty (objective and every constraint).
using PointFunction = std::function<PointValue(const std::vector<double>& x)>;

/// The score of a point that could not be evaluated: large, finite, never NaN.
inline constexpr double kPenalty = 1e12;

/// The global algorithms offered: GN_ISRES (native constraints), GN_DIRECT_L and GN_CRS2_LM
/// (under AUGLAG).
const std::vector<std::string>& global_algorithms();

/// The local algorithms offered: LN_COBYLA (native constraints) and LN_SBPLX (under AUGLAG).
const std::vector<std::string>& local_algorithms();

/// How to minimize.
struct OptimizerOptions {
  std::string global = "GN_ISRES";  ///< One of global_algorithms(), or "none".
  std::string local = "LN_COBYLA";  ///< One of local_algorithms(), or "none".
  int global_evaluations = 200;     ///< Budget of the global stage (all its starts), ≥ 1.
  int local_evaluations = 100;      ///< Budget of the local polish, ≥ 1.
  int starts = 1;            ///< Global runs, each with its own seed and a share of the budget.
  double max_time = 0.0;     ///< Seconds for both stages together; 0 for no limit.
  unsigned population = 0;   ///< ISRES and CRS2 population; 0 for NLopt's default.
  std::uint64_t seed = 1;    ///< NLopt's random seed (set on the optimizing thread).
  double tolerance = 1e-6;   ///< A point is feasible when every constraint is ≤ it.
  double local_step = 0.05;  ///< First step of the local polish, in the unit box.
  double xtol = 1e-7;        ///< The local polish stops when steps are below it.
};

/// @throws InvalidArgument naming the option ("global algorithm", "local algorithm", ...) and
///         the values it takes: an algorithm NLopt lacks or smc does not offer, a budget < 1, a
///         negative time, starts < 1, a tolerance ≤ 0.
void validate(const OptimizerOptions& options);

/// Where an evaluation happened.
enum class Stage { kStart, kGlobal, kLocal };

/// "start", "global" or "local".
const char* to_string(Stage stage);

/// One evaluated point.
struct HistoryEntry {
  int evaluation = 0;  ///< 1, 2, ... in order.
  Stage stage = Stage::kStart;
  std::vector<double> x;  ///< In the unit box.
  PointValue value;
  double violation = 0.0;  ///< max(0, largest constraint).
  bool feasible = false;
};

/// True when `a` is better than `b`: feasible beats infeasible, then the lower objective
/// (both feasible) or the lower violation (both infeasible).
bool better(const HistoryEntry& a, const HistoryEntry& b);

/// What minimize() found.
struct OptimizerResult {
  HistoryEntry best;                  ///< The best point of the whole history.
  std::vector<HistoryEntry> history;  ///< Every evaluation, in order.
  std::string global_result;  ///< NLopt's result code ("MAXEVAL_REACHED", ...); "" if not run.
  std::string local_result;
  std::vector<double> reported_x;  ///< The point NLopt's last stage returned (may not be best).
  double reported_objective = 0.0;
  bool stopped = false;    ///< Stopped by the caller's flag: the search is incomplete.
  bool timed_out = false;  ///< Ended by max_time: a budget like the evaluation counts.
};

/// Called after every evaluation with the entry and the best so far.
using OptimizerObserver = std::function<void(const HistoryEntry& entry, const HistoryEntry& best)>;

/// Minimizes f over [0, 1]^n from `start` (clamped into the box; evaluated first) subject to
/// its `constraints` constraint values being ≤ 0: the global stage, then the local polish
/// from the best point. Every callback into NLopt returns finite values and never throws.
/// Deterministic for a given seed.
/// @param stop checked before every evaluation; when set, both stages end and the best point so
///        far is returned with `stopped`. options.max_time ends them the same way, with
///        `timed_out`.
/// @throws InvalidArgument for invalid options or a start of the wrong size.
OptimizerResult minimize(const std::vector<double>& start, std::size_t constraints,
                         const PointFunction& f, const OptimizerOptions& options,
                         const OptimizerObserver& observer = {},
                         const std::atomic<bool>* stop = nullptr);

}  // namespace smc::study
