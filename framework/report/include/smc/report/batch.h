#pragma once
/// @file batch.h
/// The batch policy of `smc simulate`: every configuration is read, checked and designed
/// before anything flies; each run of a batch of several lands in DIR/<config stem>/; a run
/// that fails (diverges, a plant error) is a result and does not stop the others; the output
/// folder is written whole or not at all.

#include <smc/plugin_loader.h>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <smc/compose/simulate_config.h>

namespace smc::report {

/// One configuration of a batch, prepared, with the name of its run folder.
struct BatchRun {
  std::string name;  ///< The configuration file's stem; "example2" for the embedded default.
  compose::SimulationJob job;
};

/// Prepares every configuration of `files` ("" is the embedded paper example 2) with the same
/// `--set` overrides applied to each.
/// @throws ConfigError, PluginError or DesignError from the first configuration that fails;
/// Error when two files share a stem (their run folders would collide).
std::vector<BatchRun> prepare_batch(const std::vector<std::string>& files,
                                    const std::vector<std::string>& overrides,
                                    const PluginSearchPath& path,
                                    const std::vector<std::string>& unsets = {});

/// Where and how a batch writes; an empty `dir` writes nothing.
struct BatchOutput {
  std::filesystem::path dir;
  bool force = false;    ///< Replace a non-empty `dir`.
  bool degrees = false;  ///< Figures with angles in degrees.
};

/// Flies every run in order and, with an output folder, writes each into it (one run) or into
/// DIR/<name>/ (several), staged and renamed into place at the end. `on_result` sees each run
/// as it ends (to print it); `on_warning` receives notes such as a missing gnuplot.
/// How a batch went.
struct BatchVerdict {
  bool all_completed = true;  ///< Every run reached t_final.
  bool all_passed = true;     ///< Every run completed, settled and met its [requirements].
};

/// @throws Error when the output folder may not be written (checked before any run flies).
BatchVerdict fly_batch(
    const std::vector<BatchRun>& runs, const BatchOutput& output,
    const std::function<void(const BatchRun&, const SimulationResult&)>& on_result,
    const std::function<void(const std::string&)>& on_warning);

}  // namespace smc::report
