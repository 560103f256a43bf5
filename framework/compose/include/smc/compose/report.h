#pragma once
/// @file report.h
/// Human and JSON renderings of a design and of a plugin listing.

#include <smc/plugin_loader.h>
#include <nlohmann/json.hpp>
#include <ostream>
#include <vector>

#include <smc/compose/design_config.h>

namespace smc::compose {

/// Matrix as an array of rows.
nlohmann::json matrix_json(const Eigen::MatrixXd& M);

/// Complex values as rows [re, im].
nlohmann::json poles_json(const Eigen::VectorXcd& poles);

/// A parameter value: number, array, array of rows, [re, im] pairs or strings.
nlohmann::json parameter_json(const ParameterValue& value);

/// The design as one JSON object (see README, "smc design --json").
/// @throws Error if any computed number is not finite (never passes a NaN on).
nlohmann::json design_json(const DesignJob& job);

/// The readable summary printed by `smc design`.
void print_design(std::ostream& out, const DesignJob& job);

/// `smc plugins` as a table, or as JSON.
void print_plugins(std::ostream& out, const std::vector<PluginListing>& listing,
                   const PluginSearchPath& path);
nlohmann::json plugins_json(const std::vector<PluginListing>& listing,
                            const PluginSearchPath& path);

}  // namespace smc::compose
