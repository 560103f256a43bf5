#pragma once
/// @file process_plants.h
/// Plants made in this process by a factory instead of loaded from a library: the Python
/// bindings' `smc.PythonPlant`. A configuration names one as it names a plugin, by its
/// reference `<scheme>:<name>` (`plugin = "python:msd"`); the plant is configured and checked
/// as a plugin's is (plugin_loader.h).

#include <smc/core/parameters.h>
#include <smc/core/plant.h>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <smc/plugin_loader.h>

namespace smc {

/// Makes a fresh, unconfigured plant. Called from any thread.
using PlantFactory = std::function<std::shared_ptr<Plant>()>;

/// True when `reference` has the in-process form `<scheme>:<name>` (a ':' after a non-empty
/// scheme of letters, no '/'), false for a plugin name or path.
bool is_process_reference(const std::string& reference);

/// Registers (or replaces) the plant made by `factory` under `reference`. Thread-safe.
/// @throws InvalidArgument when `reference` is not of the in-process form or `factory` is empty.
void register_process_plant(const std::string& reference, PlantFactory factory);

/// Removes the plant registered as `reference` (nothing when there is none). Thread-safe.
void unregister_process_plant(const std::string& reference);

/// The references registered, sorted.
std::vector<std::string> process_plants();

/// A plant of the factory registered as `reference`, configured with `params` and checked as
/// load_plant_library() checks a plugin's (parameter list, configuration, metadata, nominal
/// model). Its make_instance() and make_configured() call the factory again.
/// @throws PluginError kNotFound (listing those registered) for an unknown reference, and as
///         load_plant_library() does; InvalidArgument for parameters that do not fit its list.
LoadedPlant load_process_plant(const std::string& reference, const ParameterSet& params);

}  // namespace smc
