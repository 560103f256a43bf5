#pragma once
/// @file metric_paths.h
/// Every metric of a run by one dotted path: the path of the value under "metrics" in
/// summary.json, e.g. "reaching_time", "max_abs_error.h",
/// "chatter.inputs.delta_e.total_variation_rate". The tuner's objective, comparison tables,
/// Monte Carlo statistics and summary.json all read metrics through these functions.

#include <smc/core/metrics.h>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace smc {

/// Calls `visit` with the path segments and the value of every metric of `m`, in the order of
/// summary.json. A value is empty where the metric is undefined (a run that never reached the
/// sliding mode has no reaching time).
void visit_metrics(const Metrics& m, const std::function<void(const std::vector<std::string>& path,
                                                              std::optional<double> value)>& visit);

/// Every valid path for the metrics of `m`, joined with '.'.
std::vector<std::string> metric_paths(const Metrics& m);

/// The metric at `path` (a leading "metrics." is accepted). Empty if it is undefined in this run.
/// @throws InvalidArgument for a path that names no metric, with the nearest valid one.
std::optional<double> metric_value(const Metrics& m, const std::string& path);

/// metric_value() of each of `paths`, in their order, from one pass over the metrics (a study
/// reads several per flight).
/// @throws InvalidArgument as metric_value() does, for the first path that names no metric.
std::vector<std::optional<double>> metric_values(const Metrics& m,
                                                 const std::vector<std::string>& paths);

/// Metrics with the names, but no values, that a run of a plant with these states and inputs,
/// `sliding` sliding variables and these tracked outputs produces: metric_paths() of it lists
/// the paths before anything has flown. `estimated`: an output-feedback run, with the
/// estimation group.
Metrics metric_layout(const std::vector<std::string>& states,
                      const std::vector<std::string>& inputs, Eigen::Index sliding,
                      const std::vector<std::string>& tracked, bool estimated = false);

}  // namespace smc
