#pragma once
/// @file compare_report.h
/// A comparison's table as Markdown, CSV and compare.json.

#include <nlohmann/json.hpp>
#include <string>

#include <smc/compose/compare_run.h>

namespace smc::report {

/// The table as Markdown: one row per variant and scenario, then the ranking.
std::string compare_markdown(const compose::CompareJob& job, const study::CompareResult& result);
/// The table as CSV: one line per variant and scenario, every metric column by its path.
std::string compare_csv(const compose::CompareJob& job, const study::CompareResult& result);
/// compare.json: the grid, every row with its overrides, status, verdict and full metrics (as
/// summary.json has them), the tunings and the ranking.
nlohmann::json compare_json(const compose::CompareJob& job, const study::CompareResult& result);

}  // namespace smc::report
