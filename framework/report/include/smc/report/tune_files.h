#pragma once
/// @file tune_files.h
/// A tuning's whole output folder.

#include <filesystem>
#include <string>
#include <vector>

#include <smc/compose/tune_run.h>
#include <smc/report/tune_report.h>

namespace smc::report {

/// Writes tuned.toml, tuning.json, report.md, convergence.png and, per scenario,
/// scenarios/<name>/ (trajectory.csv, summary.json and figures of the tuned controller) into
/// `dir`, all at once (staged, then renamed); with a sweep, pareto.csv and pareto.png too.
/// `force` replaces a non-empty folder.
/// @returns notes on figures that could not be drawn.
std::vector<std::string> write_tuning(const std::filesystem::path& dir, bool force,
                                      const compose::TuneJob& job, const study::TuneResult& result,
                                      const TuneExtras& extras = {});

}  // namespace smc::report
