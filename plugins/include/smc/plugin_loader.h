#pragma once
/// @file plugin_loader.h
/// Finds, checks and loads plant plugins with Boost.DLL.
///
/// Resolution order for a plant reference: an explicit path (it contains '/' or ends in
/// ".so") is used as is; otherwise `<name>.so` is looked up in the search folders:
/// `SMC_PLUGIN_PATH` (colon separated) first, then the plugin folder next to the running
/// program (`<exe>/../lib/smc/plugins`), then the installed plugin folder. The working
/// directory is never searched implicitly.

#include <smc/core/parameters.h>
#include <smc/core/plant.h>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace smc {

/// Ordered list of folders that plugins are looked up in.
struct PluginSearchPath {
  std::vector<std::filesystem::path> folders;

  /// SMC_PLUGIN_PATH, then `<exe>/../lib/smc/plugins` (or `own_folder` when given: the
  /// Python module's plugin folder, whose program is the interpreter), then the installed
  /// plugin folder; folders that do not exist are kept (they are listed in not-found errors)
  /// but skipped.
  static PluginSearchPath from_environment(const std::filesystem::path& own_folder = {});
};

/// A configured plant and where it came from. The plant keeps its library loaded.
struct LoadedPlant {
  std::shared_ptr<Plant> plant;
  std::filesystem::path path;  ///< Canonical path of the library.
  PlantInfo info;              ///< info() after configuration.
  /// A fresh plant from the library already loaded, configured with the same parameters
  /// (nothing is reloaded or re-checked): one per thread for concurrent studies.
  /// @throws PluginError kFactoryThrew if the plugin's factory or configure throws.
  std::function<std::shared_ptr<Plant>()> make_instance;
  /// A fresh plant from the library already loaded (nothing is re-read or reloaded),
  /// configured with `params` and checked as load_plant_library() checks one: a Monte Carlo
  /// sample of plant parameters.
  /// @throws InvalidArgument for parameters that do not fit the plant's list; PluginError as
  ///         load_plant_library() does for a plant that refuses them or whose metadata or
  ///         nominal model is then inconsistent.
  std::function<std::shared_ptr<Plant>(const ParameterSet& params)> make_configured;
};

/// True when `reference` is a path to a library (it contains '/' or ends in ".so"), false
/// when it is a plant name to look up on the search path. The one rule for both.
bool is_explicit_path(const std::string& reference);

/// Turns a reference (name or path) into a library path.
/// @throws PluginError kNotFound listing the folders searched and the plants available there.
std::filesystem::path resolve_plugin(const std::string& reference, const PluginSearchPath& path);

/// Loads the library at `library`, checks its ABI record, creates the plant, configures it with
/// `params` and checks its metadata and nominal model (dimensions, finiteness).
/// @throws PluginError with the kind of the first failed check; the message names the fix.
///         A plant that refuses a parameter value in its own validation gives kFactoryThrew
///         with the plant's message.
/// @throws InvalidArgument when `params` do not fit the plant's parameter list (an unknown,
///         mistyped, non-finite or missing parameter): the user's mistake, named precisely.
LoadedPlant load_plant_library(const std::filesystem::path& library, const ParameterSet& params);

/// The parameters a plant plugin accepts, read from its unconfigured plant (a plant whose
/// states come from required parameters, like `linear`, cannot be configured without them).
/// @throws PluginError as load_plant_library() does for a library that does not load.
std::vector<ParameterSpec> plugin_parameters(const std::filesystem::path& library);

/// As load_plant_library(), but a library this process has already loaded and checked (the
/// same canonical path, size and modification time) is neither read nor checked again: the
/// plant comes from its make_configured(), configured with `params` and checked. For studies
/// that prepare one configuration many times. Such a library stays loaded for the life of the
/// process. Thread-safe.
/// @throws as load_plant_library() does.
LoadedPlant load_plant_shared(const std::filesystem::path& library, const ParameterSet& params);

/// resolve_plugin() then load_plant_library().
LoadedPlant load_plant(const std::string& reference, const ParameterSet& params,
                       const PluginSearchPath& path = PluginSearchPath::from_environment());

/// One entry of a plugin listing.
struct PluginListing {
  std::filesystem::path path;
  std::optional<PlantInfo> info;  ///< Unconfigured metadata; empty when loading failed.
  std::string version;            ///< info->version, for convenience.
  long states = -1;               ///< −1 when the dimensions depend on required parameters.
  long inputs = -1;
  std::string error;  ///< Why it could not be listed, when info is empty.
};

/// Every `*.so` in the search folders (first occurrence of a name wins), loaded and described.
/// A broken library is listed with its error rather than thrown. Each library is first loaded
/// in a child process (run_isolated): one that crashes (e.g. abort() in a static initializer)
/// or hangs is listed as broken with the signal's name, and the others are still listed.
/// Call it while the process has one thread.
std::vector<PluginListing> list_plugins(const PluginSearchPath& path);

}  // namespace smc
