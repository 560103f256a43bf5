#pragma once
// What plugin_loader.cc shares with plugin_listing.cc.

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

}  // namespace smc::detail
