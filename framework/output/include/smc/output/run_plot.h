#pragma once
/// @file run_plot.h
/// `smc plot`: the figures of runs already written by `smc simulate --out`, redrawn from their
/// trajectory.csv and summary.json, alone or overlaid.

#include <filesystem>
#include <string>
#include <vector>

namespace smc::output {

/// What to draw and where.
struct PlotRequest {
  std::vector<std::filesystem::path> runs;  ///< Run folders; several are overlaid.
  std::filesystem::path out;                ///< Empty: into the run's own folder (one run only).
  bool force = false;                       ///< Replace a non-empty `out`.
  std::string format = "png";               ///< png, svg or pdf.
  bool degrees = false;                     ///< Angles (rad, rad/s) in degrees.
  std::vector<std::string> signals;         ///< Only these trajectory columns, in one figure.
  std::vector<std::string> labels;          ///< Curve labels per run (default: the folder names).
  /// Only these of the standard figures (by stem: tracking, states, commanded_inputs,
  /// actual_inputs, sliding); empty for all.
  std::vector<std::string> figures;
  std::string title;  ///< The figures' title (default: the run's, or "A vs B" for an overlay).
};

/// Draws the figures of `request`, each written whole or not at all (staged, then renamed).
/// @returns the files written, relative to the output folder; `note` says what gnuplot could
///          not draw, or that gnuplot is missing.
/// @throws Error for a folder that is not a run (no summary.json or trajectory.csv), runs whose
///         trajectories have different columns, several runs without `out`, a bad format or
///         an unknown signal (with the nearest name), or an output folder that may not be
///         written.
std::vector<std::string> plot_runs(const PlotRequest& request, std::string& note);

}  // namespace smc::output
