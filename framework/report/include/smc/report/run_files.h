#pragma once
/// @file run_files.h
/// The files of one run: trajectory.csv, summary.json and the gnuplot figures.

#include <smc/core/simulation.h>
#include <filesystem>
#include <string>
#include <vector>

#include <smc/compose/simulate_config.h>

namespace smc::report {

/// The trajectory as CSV: a header of column names, then one row per logged instant, every
/// number the shortest text that reads back to the same double.
std::string trajectory_csv(const Trajectory& trajectory);

/// Writes `trajectory.csv`, `summary.json` and the figures of one run into `stage` (angles in
/// degrees when `degrees`).
/// @returns the figure file names written (empty when gnuplot is missing); `plot_note` says
/// why figures are missing.
std::vector<std::string> write_run(const std::filesystem::path& stage,
                                   const compose::SimulationJob& job,
                                   const SimulationResult& result, std::string& plot_note,
                                   bool degrees = false);

}  // namespace smc::report
