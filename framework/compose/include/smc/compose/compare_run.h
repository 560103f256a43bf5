#pragma once
/// @file compare_run.h
/// A configuration with [compare] → a comparison (study/compare.h) whose cells are the grid's
/// configurations: every variant of the grid on every scenario, tuned first where asked,
/// ranked by one metric. The CLI, the MPI sweeps and the Python bindings call these.

#include <smc/base/runner.h>
#include <smc/core/simulation.h>
#include <smc/core/verdict.h>
#include <smc/study/compare.h>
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
  /// The cells as study::run_compare() flies them: each a configuration of the grid, a tuning
  /// its [tune] on the grid's scenarios.
  std::shared_ptr<const study::CompareCells> cells;
};

/// Reads [compare], builds every cell's configuration and prepares each once, so that a
/// mistake in the grid stops it before anything flies: an unknown key (UnknownKeyError, with
/// the nearest) or a key that cannot be set anywhere, in any cell. A cell that fails otherwise
/// (a design that is impossible, a plant that refuses a value) is not an error: it becomes a
/// row with its reason.
/// @throws ConfigError (located) for the grid's mistakes, and as read_compare() does.
CompareJob prepare_compare(const Config& config, const PluginSearchPath& path,
                           std::size_t threads = 0);

/// study::run_compare() of the job's cells, ranked by its [compare] rank_by, on `runner`
/// (default: job.threads threads of this process). Each variant marked tuned is tuned with
/// [tune] of its own configuration, the grid's scenarios its scenarios when [tune] names none.
study::CompareResult run_compare(const CompareJob& job,
                                 study::CompareLog log = study::CompareLog::kMetricsOnly,
                                 const std::function<void(std::size_t, std::size_t)>& progress = {},
                                 const std::atomic<bool>* stop = nullptr,
                                 const Runner* runner = nullptr);

/// study::compare_task() of the job's cells. The job must outlive it.
Runner::Task compare_task(const CompareJob& job, const std::atomic<bool>* stop);

/// The configuration of a cell as the comparison flew it (tuned values set).
Config cell_config(const CompareJob& job, const study::CompareResult& result,
                   const study::CompareRow& row);

}  // namespace smc::compose
