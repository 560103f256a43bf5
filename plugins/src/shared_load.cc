// load_plant() and load_plant_shared(), the callers' ways in to load_plant_library()
// (plugin_loader.h): by reference, and once per process.

#include <smc/plugin_loader.h>

#include <map>
#include <mutex>
#include <optional>
#include <system_error>

namespace smc {

namespace fs = std::filesystem;

LoadedPlant load_plant_shared(const fs::path& library, const ParameterSet& params) {
  struct Entry {
    std::uintmax_t size = 0;
    fs::file_time_type modified;
    LoadedPlant loaded;
  };
  static std::mutex mutex;
  static std::map<fs::path, Entry> cache;
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(library, ec);
  const std::uintmax_t size = ec ? 0 : fs::file_size(canonical, ec);
  const fs::file_time_type modified =
      ec ? fs::file_time_type{} : fs::last_write_time(canonical, ec);
  if (ec) return load_plant_library(library, params);  // load_plant_library() says why.
  std::optional<LoadedPlant> known;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(canonical);
    if (it != cache.end() && it->second.size == size && it->second.modified == modified) {
      known = it->second.loaded;
    }
  }
  if (!known) {
    LoadedPlant loaded = load_plant_library(library, params);
    const std::lock_guard<std::mutex> lock(mutex);
    cache[canonical] = Entry{size, modified, loaded};
    return loaded;
  }
  LoadedPlant out;
  out.path = known->path;
  out.plant = known->make_configured(params);
  out.info = out.plant->info();  // Checked by make_configured().
  out.make_configured = known->make_configured;
  out.make_instance = [configured = known->make_configured, params] { return configured(params); };
  return out;
}

LoadedPlant load_plant(const std::string& reference, const ParameterSet& params,
                       const PluginSearchPath& path) {
  return load_plant_library(resolve_plugin(reference, path), params);
}

}  // namespace smc
