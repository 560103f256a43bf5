#pragma once
/// @file tune.h
/// The tuner: the variables (any numeric parameter, by name) that minimize an objective on
/// metrics, aggregated over scenarios, subject to bounds on metrics and the settled test on
/// every scenario. NLopt does the search (optimize.h); a flight is whatever the Scenarios
/// give (the configuration layer flies a plant plugin; tests fly functions).

#include <smc/base/runner.h>
#include <smc/core/simulation.h>
#include <smc/core/verdict.h>
#include <smc/study/flight.h>
#include <smc/study/optimize.h>
#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace smc::study {

/// One tuned value, by the key that sets it ("reaching.rho", "reaching.lambda[0]").
struct TuneVariable {
  std::string key;
  double lower = 0.0;
  double upper = 1.0;
  std::optional<double> start;  ///< Default: the middle (geometric on a log scale).
  bool log = false;             ///< Search log(value) (bounds > 0).

  double to_unit(double value) const;  ///< Into [0, 1].
  double from_unit(double u) const;    ///< Out of [0, 1] (u clamped).
  double initial() const;              ///< start, or the middle.
};

/// A term of the objective: weight · metric / scale.
struct ObjectiveTerm {
  std::string metric;  ///< A metric path ("chatter.inputs.dE_cmd.total_variation_rate").
  double weight = 1.0;
  double scale = 1.0;  ///< > 0, in the metric's unit.
};

/// How the objective combines scenarios.
enum class Aggregate {
  kMax,         ///< The worst scenario.
  kMean,        ///< The mean.
  kMeanPlusMax  ///< mean + max_weight · max.
};

/// The tuning problem.
struct TuneSpec {
  std::vector<TuneVariable> variables;
  std::vector<ObjectiveTerm> objective;
  std::vector<MetricBound> constraints;  ///< Must hold on every scenario.
  bool settled = true;                   ///< Every scenario must settle (a constraint too).
  Aggregate aggregate = Aggregate::kMax;
  double max_weight = 1.0;  ///< w of kMeanPlusMax, ≥ 0.
  OptimizerOptions optimizer;
  /// Scenarios flown at once; 0 for one thread per scenario (at most four per hardware
  /// thread). The result does not depend on it.
  std::size_t threads = 0;
  bool sensitivity = true;  ///< Measure the sensitivity table at the optimum.
  /// Noise realizations every point flies on each noisy scenario (Scenarios::noisy()), ≥ 1:
  /// realizations 0 .. K − 1, the same for every point (common random numbers). Each
  /// constraint must hold on every one; the objective aggregates over them as over scenarios
  /// (see score()). A scenario without noise flies once.
  std::size_t realizations = 1;
  /// Fresh realizations (K .. K + V − 1) the tuned point flies on each noisy scenario after
  /// the search (one flight of a scenario without noise); 0 turns the validation off.
  std::size_t validation = 20;
  /// Re-fly the optimum with each variable moved (cliff_moves()) and flag every constraint
  /// that flips from met to missed.
  bool cliffs = true;
};

/// @throws InvalidArgument naming the variable: a non-finite bound, lower ≥ upper, a log scale
///         with a bound ≤ 0, a start outside its bounds.
void validate(const TuneVariable& variable);

/// @throws InvalidArgument naming the term's metric: a scale ≤ 0 or a weight < 0.
void validate(const ObjectiveTerm& term);

/// Every variable and term as above, and: no variable, a key given twice, no objective term,
/// max_weight < 0, invalid optimizer options.
/// @throws InvalidArgument naming the variable or term: no variable, a key given twice,
///         lower ≥ upper, a non-finite bound, a log scale with a bound ≤ 0, a start outside its
///         bounds, no objective term, a scale ≤ 0, a weight < 0, max_weight < 0, or invalid
///         optimizer options, realizations = 0.
void validate(const TuneSpec& spec);

/// The scenarios a point is flown on.
class Scenarios {
 public:
  virtual ~Scenarios() = default;
  virtual std::size_t size() const = 0;
  virtual std::string name(std::size_t k) const = 0;
  /// True when scenario k's flights depend on the noise realization (it has measurement
  /// noise). False (the default): every realization is the same flight, flown once.
  virtual bool noisy(std::size_t /*k*/) const { return false; }
  /// Flies scenario k with the variables at `values` (their own units) on noise realization
  /// `realization`: the same noise for the same realization at every point, a different one
  /// (a seed never repeated within the scenario) for each realization; a scenario that is not
  /// noisy() ignores it. Flights may run at once on different threads, the same scenario's
  /// too (on other realizations or points). Expected failures (a design that is impossible for
  /// these values) are a Flight with `failure`.
  virtual Flight fly(std::size_t k, const std::vector<double>& values,
                     std::size_t realization) const = 0;
};

/// How a point scored over every scenario.
struct PointScore {
  std::vector<double> values;       ///< The variables, in their own units.
  double objective = 0.0;           ///< Aggregated over the scenarios and realizations.
  std::vector<double> constraints;  ///< Each constraint's worst margin over every flight.
  double violation = 0.0;           ///< max(0, the largest constraint).
  bool feasible = false;
  /// Each scenario over its realizations: the objective aggregated over them (as the point's
  /// is over scenarios), each objective term their mean (undefined if undefined on any),
  /// each constraint's value and margin and the settling of its worst realization, the first
  /// failure ("realization r: ..." when there are several). One realization: that flight.
  std::vector<ScenarioScore> scenarios;
  /// Each scenario's flights, one per realization flown (one for a scenario without noise).
  std::vector<std::vector<ScenarioScore>> flights;
};

/// The names of the constraints in the order of PointScore::constraints: "completed" (every
/// scenario designed and flew to t_final), each bound's text, then "settled" when the spec
/// requires it.
std::vector<std::string> constraint_names(const TuneSpec& spec);

/// The objective of a scenario that failed or did not complete, times (2 − t_end/t_final).
inline constexpr double kFailedObjective = 1e9;
/// Its margin on every constraint, times (2 − t_end/t_final).
inline constexpr double kFailedMargin = 1e7;
/// The largest margin a bound or the settled test is given (beyond, all count the same).
inline constexpr double kMarginLimit = 1e6;

/// Scores `values` on every scenario (in parallel, spec.threads), each noisy scenario on
/// realizations 0 .. spec.realizations − 1. The margin of completed is
/// −1 for a flight that completed; that of a bound
/// `m <= b` is (m − b)/|b| (or m − b when b = 0), that of settled is excess − 1; a bound on an
/// undefined metric has margin 1; margins are clamped to ±kMarginLimit. A scenario that failed
/// or did not complete scores kFailedObjective · (2 − t_end/t_final) on the objective and
/// kFailedMargin · (2 − t_end/t_final) on every constraint: finite, and better the later it
/// stopped. The objective of a point: over every flight as over the scenarios, with
/// mean_k and max_k the mean and the worst of scenario k's flights: max (the worst flight),
/// mean (the mean over scenarios of mean_k), mean+max (that mean + max_weight · the worst
/// flight); with one realization, exactly the aggregate over scenarios. Each constraint is its
/// worst margin over every flight.
/// The scenarios fly on `runner` (default: spec.threads threads of this process), each
/// scored where it flew by score_task(); the scores are the same wherever they flew.
/// @throws InvalidArgument for a metric path that names no metric (checked on every flight).
PointScore score(const TuneSpec& spec, const Scenarios& scenarios,
                 const std::vector<double>& values, const Runner* runner = nullptr);

/// score() on the given realizations of each scenario: `realizations[k]` lists scenario k's
/// (flown in that order; at least one each). score() is this with 0 .. K − 1 on noisy
/// scenarios and {0} on the others.
/// @throws InvalidArgument for a list of the wrong size or an empty one, or a bad metric path.
PointScore score_on(const TuneSpec& spec, const Scenarios& scenarios,
                    const std::vector<double>& values,
                    const std::vector<std::vector<std::size_t>>& realizations,
                    const Runner* runner = nullptr);

/// The task of a Runner whose input encodes (ByteWriter) the values (put_doubles()), then the
/// scenario and the realization (put_size() each): it flies that flight and returns its
/// encoded ScenarioScore (score_codec.h). The spec and scenarios must outlive it.
Runner::Task score_task(const TuneSpec& spec, const Scenarios& scenarios);

/// The constraint that binds at a point: the largest margin (violated most, or the least
/// slack) and the scenario where it is largest.
struct Binding {
  std::size_t constraint = 0;  ///< Index into constraint_names().
  std::size_t scenario = 0;
  double margin = 0.0;  ///< Its margin there: > 0 violated; −margin is the relative slack.
};
/// The slack within which a met constraint binds: 1% of its bound.
inline constexpr double kBindingSlack = 0.01;
/// The binding constraint of `point`: the one with the largest margin, on the scenario where
/// it is largest; none when every constraint has a margin below −slack (more than 1% slack by
/// default: nothing binds).
std::optional<Binding> binding(const PointScore& point, double slack = kBindingSlack);

/// How the objective and each constraint move when one variable changes by 10% at the
/// optimum (by 1% of its range when that is more, so that a value at 0 moves too; downwards
/// when upwards would leave the range).
struct Sensitivity {
  std::string variable;
  double from = 0.0;
  double to = 0.0;
  double objective = 0.0;           ///< Change of the objective.
  std::vector<double> constraints;  ///< Change of each constraint's margin.
};

/// How the tuned point fared on fresh noise (TuneSpec::validation) on one scenario.
struct ScenarioValidation {
  std::string name;
  bool noisy = false;       ///< False: one deterministic flight, the one tuned on.
  std::size_t flights = 0;  ///< Flown: the fresh realizations, or 1 without noise.
  std::size_t passed = 0;   ///< Flights that met every constraint.
  std::vector<std::size_t> constraint_passed;  ///< Per constraint: flights that met it.
  std::vector<double> worst;  ///< Per constraint: its largest margin over the flights.
};

/// The validation of the tuned point.
struct Validation {
  std::size_t tuned_on = 1;      ///< The realizations tuned on (TuneSpec::realizations).
  std::size_t realizations = 0;  ///< Fresh realizations asked per noisy scenario.
  std::size_t first = 0;         ///< The first fresh realization's index (= tuned_on).
  std::vector<ScenarioValidation> scenarios;
};

/// Flies `values` on `validation` fresh realizations (spec.realizations onward, disjoint from
/// those tuned on) of every noisy scenario and once on the others, and counts the flights that
/// met each constraint (margin ≤ spec.optimizer.tolerance) and all of them.
Validation validate_point(const TuneSpec& spec, const Scenarios& scenarios,
                          const std::vector<double>& values, std::size_t validation,
                          const Runner* runner = nullptr);

/// One neighbour of the optimum: variable `variable` moved from its value to `to`.
struct CliffMove {
  std::size_t variable = 0;
  std::string how;  ///< "+5% of value", "-1% of range".
  double from = 0.0;
  double to = 0.0;
};

/// The neighbours a cliff check flies: each variable moved by ±5% of its value (skipped at
/// 0) and ±1% of its range, clamped to its bounds; a move that clamps back onto the value, or
/// onto a neighbour already listed for that variable, is left out.
std::vector<CliffMove> cliff_moves(const TuneSpec& spec, const std::vector<double>& values);

/// A constraint that holds at the optimum on a scenario and not at a neighbour.
struct Cliff {
  CliffMove move;
  std::size_t scenario = 0;
  std::size_t constraint = 0;  ///< Index into constraint_names().
  double margin = 0.0;         ///< At the optimum (≤ tolerance).
  double neighbour = 0.0;      ///< At the neighbour (> tolerance).
};

/// What tune() found.
struct TuneResult {
  PointScore start;  ///< The starting point.
  PointScore best;   ///< The best point, flown again after the search.
  OptimizerResult optimizer;
  int evaluations = 0;   ///< Points scored by the search (the start included).
  bool complete = true;  ///< False when stopped by the caller's flag (max_time is a budget).
  std::vector<Sensitivity> sensitivity;
  /// The tuned point on fresh noise; none when spec.validation = 0 or the run was stopped.
  std::optional<Validation> validation;
  /// The neighbours flown by the cliff check (none: not run; fewer when `stop` was set during
  /// it).
  std::vector<CliffMove> moves;
  std::vector<Cliff> cliffs;    ///< Every constraint that flips at one of them.
  double seconds = 0.0;         ///< Wall time of the whole tuning.
  double flight_seconds = 0.0;  ///< Of it, wall time spent flying scenarios.
};

/// Called after every evaluation of the search.
using TuneObserver = std::function<void(const HistoryEntry& entry, const HistoryEntry& best)>;

/// Minimizes the objective subject to the constraints over the variables' box. The start is
/// scored first (a bad metric path throws there); the best point is re-flown at the end.
/// Deterministic for a seed, whatever spec.threads and wherever `runner` flies the scenarios
/// (every point is scored through score()).
/// @throws InvalidArgument for an invalid spec or metric path, or no scenario.
TuneResult tune(const TuneSpec& spec, const Scenarios& scenarios, const TuneObserver& observer = {},
                const std::atomic<bool>* stop = nullptr, const Runner* runner = nullptr);

}  // namespace smc::study
