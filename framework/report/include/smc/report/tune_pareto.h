#pragma once
/// @file tune_pareto.h
/// `smc tune --pareto K`: the trade-off between the objective (chatter) and a tracking error,
/// traced by tuning again with the error's bound swept over K values.

#include <smc/study/tune.h>
#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include <smc/compose/tune_run.h>

namespace smc::report {

/// One point of the front: the bound it was tuned with and what the tuner found.
struct ParetoPoint {
  double bound = 0.0;
  study::PointScore best;
  double achieved = 0.0;  ///< The bounded metric at `best`, worst over the scenarios.
  int evaluations = 0;
};

/// The sweep of one bound.
struct ParetoSweep {
  std::size_t constraint = 0;  ///< Index of the swept bound in TuneSpec::constraints.
  std::string metric;          ///< Its metric path ("max_abs_error.h").
  std::vector<ParetoPoint> points;
  bool complete = true;  ///< False when stopped.
};

/// The bound a sweep moves: the first bound `max_abs_error.<output> <= b` of the tuning.
/// @throws ConfigError naming the fix when there is none.
std::size_t pareto_constraint(const compose::TuneJob& job);

/// Tunes `k` ≥ 2 more times with the swept bound at k values evenly spaced over
/// [0.5 b, 1.5 b] (b as configured), each started from the previous point's values (the first
/// from `tuned`), with the tuning's budgets.
/// @throws ConfigError for k < 2 or no bound to sweep.
ParetoSweep pareto_sweep(const compose::TuneJob& job, const study::TuneResult& tuned, int k,
                         const std::atomic<bool>* stop = nullptr);

/// The worst value over the scenarios of constraint `j`'s metric at `p` (NaN if undefined).
double worst_value(const study::PointScore& p, std::size_t bound);

/// pareto.csv and the gnuplot script of pareto.png (objective against the achieved error, the
/// front, the configured start point and the tuned point marked) in `dir`.
/// @returns the script.
std::string write_pareto_data(const std::filesystem::path& dir, const compose::TuneJob& job,
                              const study::TuneResult& tuned, const ParetoSweep& sweep);

}  // namespace smc::report
