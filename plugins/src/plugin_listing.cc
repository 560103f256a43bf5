// list_plugins(): every library of the search path, each first loaded in a child process.
#include <smc/isolated.h>
#include <smc/plugin_loader.h>
#include <set>

#include "loader_detail.h"

namespace smc {

std::vector<PluginListing> list_plugins(const PluginSearchPath& path) {
  std::vector<PluginListing> listings;
  std::set<std::string> seen;
  // Loads a library and reads its unconfigured metadata; throws on any failure.
  const auto describe = [](PluginListing& entry) {
    detail::UnconfiguredPlant u = detail::open_unconfigured_plant(entry.path);
    entry.path = u.path;
    PlantInfo info = std::move(u.info);
    entry.version = info.version;
    if (!info.state_names.empty()) entry.states = static_cast<long>(info.state_names.size());
    if (!info.input_names.empty()) entry.inputs = static_cast<long>(info.input_names.size());
    entry.info = std::move(info);
  };
  for (const auto& folder : path.folders) {
    for (const auto& file : detail::plugin_files_of(folder)) {
      if (!seen.insert(file.stem().string()).second) continue;
      PluginListing entry;
      entry.path = file;
      // First in a child process: a library that crashes or hangs when loaded is listed as
      // broken, and the listing goes on.
      const IsolatedResult probe = run_isolated([&] {
        PluginListing trial;
        trial.path = file;
        describe(trial);
        return std::string();
      });
      if (!probe.completed) {
        entry.error = detail::quoted_path(file.filename()) + " " + probe.failure +
                      " while it was loaded in a child process; fix its static initializers "
                      "and factory (smc itself was not affected)";
        listings.push_back(std::move(entry));
        continue;
      }
      try {
        describe(entry);
      } catch (const std::exception& e) {
        // Host-owned: every exception from plugin code was already copied into a PluginError.
        entry.error = e.what();
      }
      listings.push_back(std::move(entry));
    }
  }
  return listings;
}

}  // namespace smc
