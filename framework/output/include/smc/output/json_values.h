#pragma once
/// @file json_values.h
/// The JSON shapes of smc's values: matrices, complex lists, plant parameters and
/// configuration tables.

#include <smc/core/plant.h>
#include <smc/core/simulation.h>
#include <toml++/toml.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

namespace smc::output {

/// Matrix as an array of rows.
nlohmann::json matrix_json(const Eigen::MatrixXd& M);

/// Complex values as rows [re, im].
nlohmann::json poles_json(const Eigen::VectorXcd& poles);

/// A parameter value: number, array, array of rows, [re, im] pairs or strings.
nlohmann::json parameter_json(const ParameterValue& value);

/// A parameter's specification: name, kind, accepts, unit, description, default (or null),
/// required. The one shape of `smc components --json` and `smc plugins NAME --json`.
nlohmann::json parameter_spec_json(const ParameterSpec& spec);

/// A TOML table as JSON (the `config` and `reference` of summary.json and of design --json).
nlohmann::json table_json(const toml::table& table);

}  // namespace smc::output
