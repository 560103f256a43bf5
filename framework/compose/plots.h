#pragma once
/// @file plots.h
/// Figures of a run rendered with gnuplot (pngcairo) from its trajectory.csv.

#include <smc/simulation.h>
#include <filesystem>
#include <string>
#include <vector>

namespace smc::compose {

/// What the figures show, by trajectory column index (0-based).
struct PlotLayout {
  std::string title;
  std::vector<std::pair<std::string, int>> states;   ///< name, column.
  std::vector<std::pair<std::string, int>> inputs;   ///< commanded input name, column.
  std::vector<std::pair<std::string, int>> actual;   ///< actual input name, column.
  std::vector<std::pair<double, double>> limits;     ///< per actual input (±inf: none).
  std::vector<std::pair<std::string, int>> sliding;  ///< s_i, column.
  std::vector<std::pair<int, int>> tracking;         ///< (output column, ref column).
  std::vector<std::string> tracking_names;
};

/// The layout of a trajectory whose columns follow Simulation's order.
PlotLayout plot_layout(const Trajectory& trajectory, const PlantInfo& info, std::size_t refs,
                       const std::string& title);

/// Full path of gnuplot on PATH, or empty.
std::filesystem::path find_gnuplot();

/// Renders commanded_inputs.png, actual_inputs.png, states.png, sliding.png and (with a
/// reference) tracking.png into `dir` from `dir/csv_name`.
/// @returns the files written. Without gnuplot, returns none and sets `note`.
/// @throws Error if gnuplot fails, with its message.
std::vector<std::string> render_plots(const std::filesystem::path& dir, const std::string& csv_name,
                                      const PlotLayout& layout, std::string& note);

}  // namespace smc::compose
