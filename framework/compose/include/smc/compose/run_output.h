#pragma once
/// @file run_output.h
/// What `smc simulate` writes: trajectory.csv, summary.json and the gnuplot figures, staged in
/// a temporary folder and renamed into place, so a reader never sees half a run.

#include <smc/core/simulation.h>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include <smc/compose/simulate_config.h>

namespace smc::compose {

/// The trajectory as CSV: a header of column names, then one row per logged instant, every
/// number with 17 significant digits.
std::string trajectory_csv(const Trajectory& trajectory);

/// summary.json: stable, outcome, metrics, the resolved plant, the controller and the config.
nlohmann::json summary_json(const SimulationJob& job, const SimulationResult& result);

/// Metrics alone as JSON (part of summary_json).
nlohmann::json metrics_json(const Metrics& metrics);

/// A readable summary of a run: outcome, tracking, reaching, saturation and chatter.
void print_run(std::ostream& out, const SimulationJob& job, const SimulationResult& result);

/// Checks that `dir` may be written: absent, empty, or `force`.
/// @throws Error naming the folder and the fix (--force) otherwise.
void check_output_dir(const std::filesystem::path& dir, bool force);

/// Writes `trajectory.csv`, `summary.json` and the figures of one run into `stage`.
/// @returns the figure file names written (empty when gnuplot is missing).
std::vector<std::string> write_run(const std::filesystem::path& stage, const SimulationJob& job,
                                   const SimulationResult& result, std::string& plot_note);

/// Creates a fresh staging folder beside `dir`.
std::filesystem::path make_stage(const std::filesystem::path& dir);

/// Creates a staging folder beside `dir`, lets `fill` write into it, and renames it into place;
/// if `fill` throws, the stage is removed, `dir` is untouched and the exception propagates.
void write_staged(const std::filesystem::path& dir,
                  const std::function<void(const std::filesystem::path& stage)>& fill);

/// Replaces `dir` by `stage` (removing an old `dir` first, which check_output_dir allowed).
/// @throws Error naming the paths on failure; the stage is removed.
void commit_stage(const std::filesystem::path& stage, const std::filesystem::path& dir);

}  // namespace smc::compose
