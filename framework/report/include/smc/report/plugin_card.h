#pragma once
/// @file plugin_card.h
/// `smc plugins NAME`: one plant plugin described, from the plugin's own declarations.

#include <smc/plugin_loader.h>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

namespace smc::report {

/// The card of plugin `ref` (a name on `path` or a library path): name, version, description,
/// path, parameters (parameter_spec_json), and, configured with its defaults, its states and
/// inputs with units, input limits and the operating point, and whether its linear model is
/// the exact Jacobian. A plant that cannot be configured with its defaults alone (`linear`
/// needs A and B) has `configured` false and `needs` saying why; its parameters are still
/// listed.
/// @throws PluginError when the plugin cannot be found or does not load.
nlohmann::json plugin_card_json(const std::string& ref, const PluginSearchPath& path);

/// The card as text.
void print_plugin_card(std::ostream& out, const nlohmann::json& card);

}  // namespace smc::report
