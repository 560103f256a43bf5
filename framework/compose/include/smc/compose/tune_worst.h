#pragma once
/// @file tune_worst.h
/// Worst-case tuning over [tune.worst_case] box, as MATLAB's systune does for uncertain
/// models: tune on the scenarios; search the box for the parameters that the tuned controller
/// violates most; add them as a scenario; again, until the search finds no violating point
/// within its budget, the rounds are used up, or the scenarios admit no feasible point.

#include <smc/study/tune.h>
#include <atomic>
#include <string>
#include <vector>

#include <smc/compose/tune_run.h>

namespace smc::compose {

/// One round of the worst-case loop.
struct WorstCaseRound {
  std::vector<double> values;      ///< The tuned variables the box was searched against.
  std::vector<double> parameters;  ///< The worst point of the box found, one per box key.
  double violation = 0.0;          ///< Its largest constraint margin (≤ tolerance: none).
  int evaluations = 0;             ///< Flights of the search.
  std::string added;               ///< The scenario added for it ("" when none was).
};

/// What the loop did.
struct WorstCaseSearch {
  std::vector<WorstCaseRound> rounds;
  /// "no violating point", "rounds used up", "no feasible point on the scenarios so far" or
  /// "stopped".
  std::string stopped_because;
};

/// The box search alone: the parameters of the box (GN_DIRECT_L, then LN_SBPLX) that
/// maximize the violation of `values` flown on the base configuration with those parameters.
WorstCaseRound search_box(const TuneJob& job, const std::vector<double>& values,
                          const std::atomic<bool>* stop = nullptr);

/// The loop. `job` gains the scenarios added ("worst_1", ...); the result is the last
/// round's tuning.
/// @throws ConfigError when a box key does not fit the configuration.
study::TuneResult tune_worst_case(TuneJob& job, WorstCaseSearch& search,
                                  const study::TuneObserver& observer = {},
                                  const std::atomic<bool>* stop = nullptr);

}  // namespace smc::compose
