#pragma once
/// @file compare.h
/// A comparison: every variant of a grid flown on every scenario, the variants marked tuned
/// tuned first, and the variants ranked by one metric on their worst scenario. The loop runs
/// on any Runner (threads, MPI ranks) and its result does not depend on where a cell flew;
/// what a cell is (a configuration, a problem) is the CompareCells' business.

#include <smc/base/runner.h>
#include <smc/core/simulation.h>
#include <smc/core/verdict.h>
#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace smc::study {

/// One tuning of a variant marked tuned.
struct CompareTuning {
  std::vector<std::pair<std::string, double>> values;  ///< (key, tuned value).
  bool feasible = false;
  double objective = 0.0;
  int evaluations = 0;
  std::string failure;  ///< Why the tuning could not run; its variant's rows fail with it.
};

/// One cell: a variant flown on a scenario.
struct CompareRow {
  std::size_t variant = 0;
  std::size_t scenario = 0;
  std::vector<std::string> unset;  ///< `--unset` keys that make the base file this cell.
  std::vector<std::string> set;    ///< `--set key=value` assignments, in order.
  /// Why the cell was not flown (its design, plant or tuning failed); empty when flown.
  std::string failure;
  /// The fingerprint of the gains the cell flew (design_fingerprint()); empty when not flown.
  std::string design;
  SimulationResult result;
  std::optional<Verdict> verdict;  ///< When flown.
  /// Completed and settled.
  bool stable() const { return verdict && verdict->completed && verdict->settling.settled; }
};

/// The metric at `path` of a flown row; empty when the row failed, when the metric is
/// undefined in its run, or when its run has no such metric (a cell whose plant or outputs
/// differ from the first one's).
std::optional<double> row_metric(const CompareRow& row, const std::string& path);

/// A variant's place in the ranking.
struct CompareRank {
  std::size_t variant = 0;
  /// The ranking metric on the variant's worst scenario; empty when a scenario failed, did
  /// not complete or has no value (such variants rank last, in grid order).
  std::optional<double> worst;
  std::size_t worst_scenario = 0;
  bool stable_everywhere = false;
  bool passes_everywhere = false;  ///< Completed, settled and every requirement, everywhere.
};

/// Everything a comparison found.
struct CompareResult {
  std::vector<CompareTuning> tunings;  ///< Per variant (empty values when not tuned).
  std::vector<CompareRow> rows;        ///< Variant-major: rows[v * scenarios + k].
  /// Best first: the variants that pass everywhere, then the others, each group by `worst`
  /// (lower first), variants without a value last, ties in grid order.
  std::vector<CompareRank> ranking;
  bool complete = true;  ///< False when stopped.
  double seconds = 0.0;
};

/// What run_compare() keeps of each flight.
enum class CompareLog { kMetricsOnly, kTrajectory };

/// The cells of a comparison: what run_compare() tunes and flies. Its calls may run at once
/// on several threads (and on other processes, each with its own CompareCells).
class CompareCells {
 public:
  virtual ~CompareCells() = default;
  virtual std::size_t variants() const = 0;
  virtual std::size_t scenarios() const = 0;
  /// Variant v is tuned before it flies.
  virtual bool tuned(std::size_t variant) const = 0;
  /// Tunes variant v; any failure is the tuning's `failure`. A set `stop` ends it early.
  virtual CompareTuning tune(std::size_t variant, const std::atomic<bool>* stop) const = 0;
  /// Flies row.variant on row.scenario with its tuning done (a tuning without values when the
  /// variant is not tuned): sets row.failure, or row.design, row.result and row.verdict.
  virtual void fly(const CompareTuning& tuning, CompareLog log, CompareRow& row) const = 0;
  /// How the cell of `row` is reproduced on its own: sets row.unset and row.set.
  virtual void describe(const CompareTuning& tuning, CompareRow& row) const = 0;
};

/// The task of run_compare()'s runner: a variant's tuning, or a cell's flight, as its input
/// says. A set `stop` ends a tuning early (its row then says so). `cells` must outlive it.
Runner::Task compare_task(const CompareCells& cells, const std::atomic<bool>* stop);

/// Tunes the variants marked tuned, then flies every cell, in parallel on `runner` (default:
/// `threads` threads of this process, 0 for the machine's); the result does not depend on
/// where or on how many threads. `progress` is called with (cells done, cells) on the calling
/// thread. A set `stop` ends the run early (complete false; the cells not flown say so).
/// Variants are ranked by the metric `rank_by` (rank_variants()).
CompareResult run_compare(const CompareCells& cells, const std::string& rank_by,
                          CompareLog log = CompareLog::kMetricsOnly, std::size_t threads = 0,
                          const std::function<void(std::size_t, std::size_t)>& progress = {},
                          const std::atomic<bool>* stop = nullptr, const Runner* runner = nullptr);

/// The ranking of `rows` (variant-major, `scenarios` per variant) by `rank_by`: the variants
/// that pass everywhere first, then the others, each group by the metric on its worst
/// scenario (lower first), variants without a value last, ties in grid order.
std::vector<CompareRank> rank_variants(const std::vector<CompareRow>& rows, std::size_t variants,
                                       std::size_t scenarios, const std::string& rank_by);

}  // namespace smc::study
