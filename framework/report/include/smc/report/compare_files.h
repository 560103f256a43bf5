#pragma once
/// @file compare_files.h
/// A comparison's figures and its whole output folder.

#include <smc/output/gnuplot.h>
#include <filesystem>
#include <string>
#include <vector>

#include <smc/compose/compare_run.h>

namespace smc::report {

/// The gnuplot scripts of ranking.png (the ranking metric per variant as a bar, the best at
/// the top as in the table) and heatmap.png (variant × scenario, variants top down in the
/// grid's order, each cell's value in black or white by the cell's luminance), their axes the
/// metric with its unit from the plant (metric_label()), with the data files they read
/// written into `stage`.
/// @throws Error when a data file cannot be written.
output::FigureSet compare_figure_scripts(const std::filesystem::path& stage,
                                         const compose::CompareJob& job,
                                         const study::CompareResult& result);

/// Writes compare.md, compare.csv, compare.json and the figures (per scenario the tracked
/// output and the commanded inputs of every variant overlaid, the ranking as a bar chart, the
/// variant × scenario heat map of the ranking metric) into `dir`, all at once. `result` must
/// have been flown with CompareLog::kTrajectory for the overlays. `force` replaces a
/// non-empty folder.
/// @returns notes on figures that could not be drawn.
std::vector<std::string> write_compare(const std::filesystem::path& dir, bool force,
                                       const compose::CompareJob& job,
                                       const study::CompareResult& result);

}  // namespace smc::report
