#pragma once
// What the Python functions take as a configuration, as compose reads it, and the plugin
// search path of the module.

#include <pybind11/pybind11.h>

#include <smc/plugin_loader.h>
#include <filesystem>
#include <string>

#include <smc/compose/config.h>

namespace smc::python {

/// The configuration `kind` says `payload` is: "default" (the embedded paper example 2),
/// "file" (a path), "text" (TOML) or "dict" (a dict of the TOML's keys), with `overrides`
/// (dotted key → value, or None) applied by apply_overrides(): a dict merges into its table.
/// Call with the GIL held.
/// @throws ConfigError for a bad file, text, dict or override, naming it.
compose::Config read_config(const std::string& kind, pybind11::handle payload,
                            pybind11::handle overrides);

/// The folder relative paths of a dict or TOML text are resolved against: the working one.
std::filesystem::path working_directory();

/// The threads a study of `config` runs on: `threads`, or 1 when its plant is a Python plant
/// (the GIL runs its calls one at a time; two threads handing it over were 6x slower).
std::size_t study_threads(const compose::Config& config, std::size_t threads);

/// SMC_PLUGIN_PATH, then the package's plugin folder (set_plugin_folder()), then the installed
/// one.
PluginSearchPath search_path();

/// The shipped plugins' folder, as the package found it beside itself.
void set_plugin_folder(const std::filesystem::path& folder);

}  // namespace smc::python
