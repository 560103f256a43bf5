#pragma once
/// @file compare_run.h
/// `smc compare` as a library call: a configuration with [compare] → every variant of the
/// grid flown on every scenario, tuned first where asked, ranked by one metric. The CLI, the
/// MPI sweeps and the Python bindings call these.

#include <smc/base/runner.h>
#include <smc/core/simulation.h>
#include <smc/core/verdict.h>
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <smc/compose/compare_config.h>
#include <smc/compose/config.h>
#include <smc/compose/simulate_config.h>
#include <smc/output/gnuplot.h>

namespace smc::compose {

/// One variant of the grid: a choice on every design axis.
struct CompareVariant {
  std::string name;                 ///< The choices' names joined by " / ".
  std::vector<std::size_t> choice;  ///< Index of the choice on each axis.
  bool tuned = false;               ///< Some choice asks for tuning.
};

/// The grid as prepared: every cell's configuration built and checked, its metrics known.
struct CompareJob {
  std::string config_source;
  std::string title;
  std::shared_ptr<const Config> config;  ///< The grid file as read.
  PluginSearchPath path;
  CompareSetup setup;
  std::vector<CompareVariant> variants;        ///< The Cartesian product of the axes, row-major.
  PlantInfo info;                              ///< The plant of the first cell that prepared.
  std::vector<std::string> tracked;            ///< Its tracked outputs.
  std::size_t threads = 0;                     ///< 0: the machine's.
  std::vector<std::filesystem::path> plugins;  ///< The plugin libraries its cells load.
};

/// Reads [compare], builds every cell's configuration and prepares each once, so that a
/// mistake in the grid stops it before anything flies: an unknown key (UnknownKeyError, with
/// the nearest) or a key that cannot be set anywhere, in any cell. A cell that fails otherwise
/// (a design that is impossible, a plant that refuses a value) is not an error: it becomes a
/// row with its reason.
/// @throws ConfigError (located) for the grid's mistakes, and as read_compare() does.
CompareJob prepare_compare(const Config& config, const PluginSearchPath& path,
                           std::size_t threads = 0);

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

/// Tunes the variants marked tuned (each with [tune] of its own configuration; the grid's
/// scenarios are its scenarios when [tune] names none), then flies every cell, in parallel on
/// `runner` (default: job.threads threads of this process); the result does not depend on
/// where or on how many threads. `progress` is called with (cells done, cells) on the calling
/// thread. A set `stop` ends the run early (complete false; the cells not flown say so).
CompareResult run_compare(const CompareJob& job, CompareLog log = CompareLog::kMetricsOnly,
                          const std::function<void(std::size_t, std::size_t)>& progress = {},
                          const std::atomic<bool>* stop = nullptr, const Runner* runner = nullptr);

/// The task of run_compare()'s runner: a variant's tuning, or a cell's flight, as its input
/// says. A set `stop` ends a tuning early (its row then says so). The job must outlive it.
Runner::Task compare_task(const CompareJob& job, const std::atomic<bool>* stop);

/// The configuration of a cell as the comparison flew it (tuned values set).
Config cell_config(const CompareJob& job, const CompareResult& result, const CompareRow& row);

}  // namespace smc::compose
