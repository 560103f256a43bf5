#pragma once
/// @file plots.h
/// Figures of a run rendered with gnuplot (pngcairo) from its trajectory.csv. Every name,
/// unit and title reaches gnuplot as a string literal built by gnuplot_string(), never as
/// script text; gnuplot runs without a shell.

#include <smc/core/simulation.h>
#include <filesystem>
#include <string>
#include <vector>

namespace smc::compose {

/// One plotted signal: its label, unit (may be empty) and trajectory column (0-based).
struct PlotSeries {
  std::string name;
  std::string unit;
  int column = 0;
};

/// What the figures show, by trajectory column index (0-based).
struct PlotLayout {
  std::string title;
  std::vector<PlotSeries> states;
  std::vector<PlotSeries> inputs;                 ///< Commanded inputs.
  std::vector<PlotSeries> actual;                 ///< Inputs acting on the plant.
  std::vector<std::pair<double, double>> limits;  ///< Per actual input (±inf: none).
  std::vector<PlotSeries> sliding;
  std::vector<std::pair<int, int>> tracking;  ///< (output column, ref column).
  std::vector<PlotSeries> tracking_outputs;   ///< The tracked outputs, as series.
  long long every = 1;  ///< Plot every k-th logged row (the CSV keeps them all).
};

/// The layout of a trajectory whose columns follow Simulation's order.
PlotLayout plot_layout(const Trajectory& trajectory, const PlantInfo& info, std::size_t refs,
                       const std::string& title);

/// Renders commanded_inputs.png, actual_inputs.png, states.png, sliding.png and (with a
/// reference) tracking.png into `dir` from `dir/csv_name`, all in one gnuplot process; if that
/// fails, again one process per figure, all at once, to find which. Figures are secondary: a figure
/// gnuplot cannot draw is left out and named in `note` with gnuplot's reason; nothing is thrown for
/// it.
/// @returns the files written. Without gnuplot, returns none and says so in `note`.
std::vector<std::string> render_plots(const std::filesystem::path& dir, const std::string& csv_name,
                                      const PlotLayout& layout, std::string& note);

}  // namespace smc::compose
