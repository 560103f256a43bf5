#pragma once
/// @file run_report.h
/// What a simulation reports: summary.json and the readable summary on the console.

#include <smc/core/simulation.h>
#include <nlohmann/json.hpp>
#include <ostream>

#include <smc/compose/simulate_config.h>

namespace smc::report {

/// summary.json: the outcome and the verdict (settled, requirements), the metrics with the
/// plant's units, trajectory.csv's columns with theirs, the resolved plant, the controller and
/// the config.
nlohmann::json summary_json(const compose::SimulationJob& job, const SimulationResult& result);

/// Metrics alone as JSON (part of summary_json), by the paths of core/metric_paths.h.
nlohmann::json metrics_json(const Metrics& metrics);

/// The verdict as JSON: completed, settled (and why not), each requirement, passed.
nlohmann::json verdict_json(const Verdict& verdict);

/// A readable summary of a run: outcome and verdict, tracking, reaching, saturation and chatter.
void print_run(std::ostream& out, const compose::SimulationJob& job,
               const SimulationResult& result);

}  // namespace smc::report
