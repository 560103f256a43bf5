#pragma once
/// @file montecarlo_report.h
/// The statistics of a Monte Carlo run's samples (fractions with Wilson intervals, quantiles,
/// rank correlations, the worst samples), report.md and montecarlo.json.

#include <smc/compose/montecarlo_run.h>
#include <smc/study/montecarlo_statistics.h>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace smc::report {

/// report.md.
std::string montecarlo_markdown(const compose::MonteCarloJob& job,
                                const std::vector<study::SampleRecord>& records,
                                const study::MonteCarloStatistics& report);
/// montecarlo.json: the plan, the fractions, quantiles, correlations and worst samples.
nlohmann::json montecarlo_json(const compose::MonteCarloJob& job,
                               const std::vector<study::SampleRecord>& records,
                               const study::MonteCarloStatistics& report);

}  // namespace smc::report
