#pragma once
/// @file montecarlo_files.h
/// The figures of a Monte Carlo run and the whole `smc montecarlo` on a folder.

#include <smc/base/runner.h>
#include <smc/output/gnuplot.h>
#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <smc/compose/montecarlo_run.h>
#include <smc/report/montecarlo_report.h>

namespace smc::report {

/// The figures of the samples: the gnuplot scripts of histograms.png (a panel per metric,
/// each with its n, its axis the metric with its unit from the plant, metric_label()) and,
/// for a significant driver, scatter.png, with the data files they read written into `dir`,
/// and a note for each figure left out. Titles are wrapped to the figure's width
/// (gnuplot_title()).
/// @throws Error when a data file cannot be written.
output::FigureSet montecarlo_figure_scripts(const std::filesystem::path& dir,
                                            const compose::MonteCarloJob& job,
                                            const std::vector<study::SampleRecord>& records,
                                            const study::MonteCarloStatistics& report);

/// histograms.png (a panel per metric, each with its n) and scatter.png (the ranking metric
/// against its driver, drawn only when a key is significant) in `dir`.
/// @returns notes on figures not drawn.
std::vector<std::string> write_montecarlo_figures(const std::filesystem::path& dir,
                                                  const compose::MonteCarloJob& job,
                                                  const std::vector<study::SampleRecord>& records,
                                                  const study::MonteCarloStatistics& report);

/// The whole command on a folder: checks it (absent or empty, or `force`; with `resume` it
/// must hold this run's run.json and samples.csv), streams samples.csv, then writes report.md,
/// montecarlo.json, histograms.png and (for a significant driver) scatter.png atomically.
/// @returns the records (all when not stopped) and notes on figures not drawn.
/// @throws Error for a folder that cannot be used, naming it and the fix.
std::vector<study::SampleRecord> run_montecarlo(
    const compose::MonteCarloJob& job, const std::filesystem::path& dir, bool force, bool resume,
    std::vector<std::string>& notes,
    const std::function<void(std::size_t, std::size_t)>& progress = {},
    const std::atomic<bool>* stop = nullptr, const Runner* runner = nullptr);

}  // namespace smc::report
