#pragma once
// What plugin_loader.cc shares with plugin_listing.cc.

#include <smc/base/error.h>
#include <smc/core/plant.h>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace smc::detail {

/// "'path'", for messages.
std::string quoted_path(const std::filesystem::path& path);

/// The `*.so` files of a folder, sorted by name; an unreadable folder gives none.
std::vector<std::filesystem::path> plugin_files_of(const std::filesystem::path& folder);

/// A plugin's plant, created and checked (ABI, metadata) but not configured.
struct UnconfiguredPlant {
  std::filesystem::path path;    ///< Canonical.
  std::shared_ptr<Plant> plant;  ///< Keeps its library loaded.
  PlantInfo info;
};

/// @throws PluginError as load_plant_library() does.
UnconfiguredPlant open_unconfigured_plant(const std::filesystem::path& library);

// Runs `call` (which enters plugin code) and turns any exception into a PluginError of `kind`.
// The plugin's message is copied into a host-owned string inside the handler, so the exception
// object (whose vtable and what() may live in the plugin) is destroyed before anything else
// happens, in particular before the library can be unloaded.
template <typename Call>
auto guarded(PluginError::Kind kind, const std::string& context, Call&& call) -> decltype(call()) {
  std::string message;
  try {
    return call();
  } catch (const std::exception& e) {
    message = e.what();
  } catch (...) {
    message = "an exception not derived from std::exception";
  }
  throw PluginError(kind, context + message);
}

/// Resolves `params` against the plant's parameter list (checked first) and configures it.
/// `path` names the plant in messages (a library, or an in-process plant's reference).
/// @throws InvalidArgument for the user's unknown, mistyped or missing parameter; PluginError
///         kFactoryThrew when the plant refuses a value, kBadMetadata for a broken list.
void configure_plant(Plant& plant, const ParameterSet& params, const std::string& name,
                     const std::filesystem::path& path);

/// The nominal model of a configured plant: finite (kNonFinite) and consistent with its
/// metadata (kBadMetadata). @throws PluginError.
void check_model(const Plant& plant, const std::string& name, const std::filesystem::path& path);

/// A plant's own parameter specifications: named, unique, defaults of their kind.
/// @throws PluginError kBadMetadata.
void check_specs(const std::vector<ParameterSpec>& specs, const std::string& plant,
                 const std::filesystem::path& path);

}  // namespace smc::detail
