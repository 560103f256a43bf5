#pragma once
/// @file plugins_report.h
/// What `smc plugins` prints: the listing of the search path and the reports of --check.

#include <smc/plant_check.h>
#include <smc/plugin_loader.h>
#include <nlohmann/json.hpp>
#include <ostream>
#include <vector>

namespace smc::report {

/// `smc plugins` as a table.
void print_plugins(std::ostream& out, const std::vector<PluginListing>& listing,
                   const PluginSearchPath& path);

/// `smc plugins --json`: the search path and every library, loadable or broken.
nlohmann::json plugins_json(const std::vector<PluginListing>& listing,
                            const PluginSearchPath& path);

/// Checks the plugin `ref` (a name on `path` or a path to a library) in a child process; a
/// library that cannot be resolved or loaded is a report with one failure, never an exception.
PlantCheckReport check_plugin_ref(const std::string& ref, const PluginSearchPath& path);

/// One `smc plugins --check --json` report: path, plant, passed and the items.
nlohmann::json check_report_json(const PlantCheckReport& report);

}  // namespace smc::report
