#pragma once
/// @file tune.h
/// The tuner: the variables (any numeric parameter, by name) that minimize an objective on
/// metrics, aggregated over scenarios, subject to bounds on metrics and the settled test on
/// every scenario. NLopt does the search (optimize.h); a flight is whatever the Scenarios
/// give (the configuration layer flies a plant plugin; tests fly functions).

#include <smc/base/runner.h>
#include <smc/core/simulation.h>
#include <smc/core/verdict.h>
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
///         optimizer options.
void validate(const TuneSpec& spec);

/// One flight as the tuner sees it.
struct Flight {
  std::string failure;  ///< Why the scenario could not be built or designed; empty when flown.
  SimulationResult result;
  Settling settling;
  /// A fingerprint of the gains flown (16 hex digits), equal for equal designs; empty when the
  /// flight has none to give (it failed before its controller was made).
  std::string design;
};

/// The scenarios a point is flown on.
class Scenarios {
 public:
  virtual ~Scenarios() = default;
  virtual std::size_t size() const = 0;
  virtual std::string name(std::size_t k) const = 0;
  /// Flies scenario k with the variables at `values` (their own units). Different scenarios
  /// may fly at once on different threads; one scenario never flies twice at once. Expected
  /// failures (a design that is impossible for these values) are a Flight with `failure`.
  virtual Flight fly(std::size_t k, const std::vector<double>& values) const = 0;
};

/// How one scenario scored at a point.
struct ScenarioScore {
  std::string name;
  std::string failure;  ///< Not designed, or not completed (with the reason); empty if flown.
  double objective = 0.0;
  std::vector<std::optional<double>> terms;   ///< Each objective metric (none if undefined).
  std::vector<std::optional<double>> values;  ///< Each constraint's metric.
  std::vector<double> margins;  ///< Each constraint (completed, bounds, settled), ≤ 0 when met.
  Settling settling;
};

/// How a point scored over every scenario.
struct PointScore {
  std::vector<double> values;       ///< The variables, in their own units.
  double objective = 0.0;           ///< Aggregated over the scenarios.
  std::vector<double> constraints;  ///< Each constraint's worst margin over the scenarios.
  double violation = 0.0;           ///< max(0, the largest constraint).
  bool feasible = false;
  std::vector<ScenarioScore> scenarios;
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

/// Scores `values` on every scenario (in parallel, spec.threads). The margin of completed is
/// −1 for a flight that completed; that of a bound
/// `m <= b` is (m − b)/|b| (or m − b when b = 0), that of settled is excess − 1; a bound on an
/// undefined metric has margin 1; margins are clamped to ±kMarginLimit. A scenario that failed
/// or did not complete scores kFailedObjective · (2 − t_end/t_final) on the objective and
/// kFailedMargin · (2 − t_end/t_final) on every constraint: finite, and better the later it
/// stopped.
/// The scenarios fly on `runner` (default: spec.threads threads of this process), each
/// scored where it flew by score_task(); the scores are the same wherever they flew.
/// @throws InvalidArgument for a metric path that names no metric (checked on every flight).
PointScore score(const TuneSpec& spec, const Scenarios& scenarios,
                 const std::vector<double>& values, const Runner* runner = nullptr);

/// The task of a Runner that scores scenario `index` at the values its input encodes (a
/// ByteWriter's put_doubles()) and returns the encoded ScenarioScore (score_codec.h). The
/// spec and scenarios must outlive it.
Runner::Task score_task(const TuneSpec& spec, const Scenarios& scenarios);

/// The constraint that binds at a point: the largest margin (violated most, or the closest
/// to active) and the scenario where it is largest.
struct Binding {
  std::size_t constraint = 0;  ///< Index into constraint_names().
  std::size_t scenario = 0;
  double margin = 0.0;
};
Binding binding(const PointScore& point);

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

/// What tune() found.
struct TuneResult {
  PointScore start;  ///< The starting point.
  PointScore best;   ///< The best point, flown again after the search.
  OptimizerResult optimizer;
  int evaluations = 0;   ///< Points scored by the search (the start included).
  bool complete = true;  ///< False when stopped by the caller's flag (max_time is a budget).
  std::vector<Sensitivity> sensitivity;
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
