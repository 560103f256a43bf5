#pragma once
// A Python dict read straight into a study::Problem and the plant's parameters: the design and
// simulate route of smc.design(dict) and smc.simulate(dict), with no TOML in between. Dicts
// with keys this route does not read ([tune], [plant.trim], noise, ...) go through compose.

#include <pybind11/pybind11.h>

#include <smc/core/parameters.h>
#include <smc/plugin_loader.h>
#include <smc/study/evaluate.h>
#include <smc/study/problem.h>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace smc::python {

/// The source a dict's errors name ("<dict>: reaching.rho: ...").
inline constexpr const char* kDictSource = "<dict>";

/// "section.key", or "key" for the top level.
inline std::string dotted(const std::string& section, const std::string& key) {
  return section.empty() ? key : section + "." + key;
}

/// What a dict says: the plant to load with its parameters, and the problem to fly on it.
struct DictProblem {
  std::string title;
  std::string plugin;         ///< plant.plugin, as given.
  ParameterSet plant_params;  ///< [plant.params].
  study::Problem problem;
  /// simulation.initial_state: the states it sets (the others start at the operating point).
  std::vector<std::pair<std::string, double>> initial_state;
  double delta = 0.0;        ///< The smoothing's width.
  nlohmann::json config;     ///< The dict as a document (design.json's "config").
  nlohmann::json reference;  ///< Its [reference], or null.
  bool has_uncertainty = false;
};

/// Whether the direct route reads every key of `dict` (a normalized configuration dict):
/// title, plant (plugin, params), surface, reaching, smoothing, reference, simulation (without
/// noise and disturbance), metrics, settling and uncertainty (declared bounds), each a dict.
bool direct_route_takes(pybind11::handle dict);

/// Reads `dict` (direct_route_takes() true). Call with the GIL held.
/// @throws ConfigError (UnknownKeyError) naming the dotted key ("<dict>: reaching.rho: ...")
///         and the fix.
DictProblem read_dict_problem(pybind11::handle dict);

/// Loads the plant of `input` and prepares its problem (for a flight, `simulate`: every metric
/// of a single run). Needs no GIL.
/// @throws PluginError, ConfigError, DesignError naming the dotted key, as compose does.
study::PreparedProblem prepare_dict_problem(const DictProblem& input, bool simulate);

/// Runs `call`, turning the errors of the study API on `problem` into errors naming the dotted
/// key of the dict that gave the value ("<dict>: reaching.rho: must be > 0").
void locate_study_errors(const study::Problem& problem, const std::function<void()>& call);

}  // namespace smc::python
