#include <smc/plugin_loader.h>

#include "loader_detail.h"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <smc/elf_check.h>
#include <smc/isolated.h>
#include <smc/plugin_api.h>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

namespace smc {

bool is_explicit_path(const std::string& reference) {
  return reference.find('/') != std::string::npos ||
         (reference.size() >= 3 && reference.compare(reference.size() - 3, 3, ".so") == 0);
}

namespace {

namespace fs = std::filesystem;
using detail::check_model;
using detail::check_specs;
using detail::configure_plant;
using detail::guarded;
using Library = boost::dll::shared_library;
using Kind = PluginError::Kind;

constexpr const char* kAbiSymbol = "smc_plugin_abi";
constexpr const char* kFactorySymbol = "smc_create_plant";
constexpr const char* kFixHint = "set SMC_PLUGIN_PATH or give a path to the .so";

std::string quoted(const fs::path& path) {
  return "'" + path.string() + "'";
}

// Deletes the plant, then lets go of the library: the plugin's code (the plant's destructor)
// runs while the library is still mapped, and the library is unloaded as soon as the last
// plant made from it is gone, whatever weak_ptrs remain.
struct PlantDeleter {
  std::shared_ptr<Library> library;
  void operator()(Plant* plant) noexcept {
    delete plant;
    library.reset();
  }
};

bool folder_exists(const fs::path& folder) {
  std::error_code ec;
  return fs::is_directory(folder, ec);
}

bool file_exists(const fs::path& file) {
  std::error_code ec;
  return fs::is_regular_file(file, ec);
}

// The `*.so` files of a folder, sorted by name; unreadable folders give nothing.
std::vector<fs::path> plugin_files(const fs::path& folder) {
  std::vector<fs::path> files;
  if (!folder_exists(folder)) return files;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& file = it->path();
    // Not only regular files: a pipe or device named *.so is listed, and refused, as broken.
    if (file.extension() == ".so" && !folder_exists(file)) files.push_back(file);
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Plant names (file stems) available in the search folders, sorted, without duplicates.
std::vector<std::string> available_names(const PluginSearchPath& path) {
  std::set<std::string> names;
  for (const auto& folder : path.folders) {
    for (const auto& file : plugin_files(folder)) names.insert(file.stem().string());
  }
  return {names.begin(), names.end()};
}

std::string describe_folders(const PluginSearchPath& path) {
  if (path.folders.empty()) return "[] (no folders)";
  std::vector<std::string> items;
  for (const auto& folder : path.folders) {
    items.push_back(folder.string() + (folder_exists(folder) ? "" : " (missing)"));
  }
  return "[" + join(items) + "]";
}

PluginError missing_file(const fs::path& library) {
  std::string where;
  if (library.is_relative()) {
    std::error_code ec;
    where = " (relative to the working directory " + fs::current_path(ec).string() + ")";
  }
  return PluginError(Kind::kNotFound,
                     "no plugin file " + quoted(library) + where + "; " + kFixHint);
}

fs::path canonical_or_throw(const fs::path& library) {
  std::error_code ec;
  fs::path canonical = fs::canonical(library, ec);
  // Anything that exists goes on to check_shared_object_file(), which names what it is.
  if (ec || !fs::exists(canonical, ec)) throw missing_file(library);
  return canonical;
}

std::shared_ptr<Library> open_library(const fs::path& library) {
  // dlopen() of a truncated or corrupt file can kill the process: check its structure first.
  check_shared_object_file(library);
  auto handle = std::make_shared<Library>();
  boost::dll::fs::error_code ec;
  // rtld_now: undefined symbols are reported here rather than as a crash on first call.
  handle->load(boost::dll::fs::path(library.string()),
               boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local, ec);
  if (!ec && handle->is_loaded()) return handle;
  // The error_code form leaves the loader's own message (dlerror) for us to read.
  const char* loader_message = dlerror();
  throw PluginError(Kind::kLoadFailed,
                    "the dynamic loader refused " + quoted(library) + ": " +
                        (loader_message != nullptr ? std::string(loader_message) : ec.message()));
}

std::string eigen_version(int world, int major, int minor) {
  return std::to_string(world) + "." + std::to_string(major) + "." + std::to_string(minor);
}

// Compares the library's ABI record with the host's; nothing of the plugin runs before this.
void check_abi(const Library& library, const fs::path& path) {
  const std::string file = quoted(path.filename());
  if (!library.has(kAbiSymbol)) {
    throw PluginError(Kind::kNotAPlugin, file + " exports no smc plant (missing symbol " +
                                             kAbiSymbol +
                                             "); was it built with smc_add_plant_plugin?");
  }
  const plugin::AbiRecord& theirs = library.get<const plugin::AbiRecord>(kAbiSymbol);
  constexpr plugin::AbiRecord ours = plugin::current_abi_record();
  const std::string rebuild =
      "; rebuild the plugin against this smc (and its Eigen) with smc_add_plant_plugin [" +
      path.string() + "]";

  // Only the first field is known to exist in a record of another ABI version.
  if (theirs.abi_version != ours.abi_version) {
    throw PluginError(Kind::kAbiMismatch, file + " was built for smc plugin ABI version " +
                                              std::to_string(theirs.abi_version) +
                                              ", but this program uses ABI version " +
                                              std::to_string(ours.abi_version) + rebuild);
  }
  if (theirs.record_size != ours.record_size) {
    throw PluginError(Kind::kAbiMismatch,
                      file + " has an ABI record of " + std::to_string(theirs.record_size) +
                          " bytes, but this program's is " + std::to_string(ours.record_size) +
                          " bytes (same ABI version " + std::to_string(ours.abi_version) + ")" +
                          rebuild);
  }

  struct Field {
    const char* name;
    long plugin;
    long host;
  };
  const Field fields[] = {
      {"record_align", theirs.record_align, ours.record_align},
      {"sizeof(PlantInfo)", theirs.plant_info_size, ours.plant_info_size},
      {"sizeof(std::string)", theirs.string_size, ours.string_size},
      {"sizeof(Eigen::MatrixXd)", theirs.matrix_size, ours.matrix_size},
      {"EIGEN_WORLD_VERSION", theirs.eigen_world, ours.eigen_world},
      {"EIGEN_MAJOR_VERSION", theirs.eigen_major, ours.eigen_major},
      {"EIGEN_MINOR_VERSION", theirs.eigen_minor, ours.eigen_minor},
      {"EIGEN_MAX_ALIGN_BYTES", theirs.eigen_max_align_bytes, ours.eigen_max_align_bytes},
  };
  std::vector<std::string> differences;
  for (const Field& field : fields) {
    if (field.plugin != field.host) {
      differences.push_back(std::string(field.name) + " is " + std::to_string(field.plugin) +
                            " in the plugin but " + std::to_string(field.host) + " here");
    }
  }
  if (!differences.empty()) {
    throw PluginError(
        Kind::kAbiMismatch,
        file + " does not match this program's plugin ABI: " + join(differences, "; ") +
            " (plugin built with Eigen " +
            eigen_version(theirs.eigen_world, theirs.eigen_major, theirs.eigen_minor) +
            ", this program with Eigen " +
            eigen_version(ours.eigen_world, ours.eigen_major, ours.eigen_minor) + ")" + rebuild);
  }
}

// Calls the plugin's factory; the returned plant keeps `library` loaded.
std::shared_ptr<Plant> create_plant(const std::shared_ptr<Library>& library, const fs::path& path) {
  const std::string file = quoted(path.filename());
  if (!library->has(kFactorySymbol)) {
    throw PluginError(Kind::kNotAPlugin,
                      file + " exports no smc plant factory (missing symbol " + kFactorySymbol +
                          "); was it built with smc_add_plant_plugin and SMC_REGISTER_PLANT?");
  }
  auto& factory = library->get_alias<plugin::Factory>(kFactorySymbol);
  Plant* raw = guarded(Kind::kFactoryThrew,
                       "the factory of " + file + " threw: ", [&] { return factory().release(); });
  if (raw == nullptr) {
    throw PluginError(Kind::kFactoryThrew, "the factory of " + file + " returned no plant");
  }
  return std::shared_ptr<Plant>(raw, PlantDeleter{library});
}

// info() of a plant, with every failure reported as kBadMetadata.
PlantInfo checked_info(const Plant& plant, const fs::path& path, const char* when) {
  PlantInfo info =
      guarded(Kind::kBadMetadata,
              "plant in " + quoted(path.filename()) + " has inconsistent metadata " + when + ": ",
              [&] { return plant.info(); });
  const std::string stem = path.stem().string();
  if (info.name != stem) {
    throw PluginError(Kind::kBadMetadata,
                      "plant in " + quoted(path.filename()) + " calls itself '" + info.name +
                          "', but a plugin's plant name must equal its file stem '" + stem +
                          "'; rename the file or fix PlantInfo::name");
  }
  return info;
}

// A library opened and checked, its plant created but not configured.
struct Unconfigured {
  fs::path path;  // Canonical.
  std::shared_ptr<Library> handle;
  std::shared_ptr<Plant> plant;
  PlantInfo info;
};

Unconfigured open_unconfigured(const fs::path& library) {
  Unconfigured u;
  u.path = canonical_or_throw(library);
  u.handle = open_library(u.path);
  check_abi(*u.handle, u.path);
  u.plant = create_plant(u.handle, u.path);
  u.info = checked_info(*u.plant, u.path, "before configuration");
  return u;
}

}  // namespace

namespace detail {

std::string quoted_path(const fs::path& path) {
  return quoted(path);
}

std::vector<fs::path> plugin_files_of(const fs::path& folder) {
  return plugin_files(folder);
}

UnconfiguredPlant open_unconfigured_plant(const fs::path& library) {
  Unconfigured u = open_unconfigured(library);
  return {u.path, u.plant, std::move(u.info)};
}

}  // namespace detail

fs::path resolve_plugin(const std::string& reference, const PluginSearchPath& path) {
  if (reference.empty()) {
    throw PluginError(Kind::kNotFound, "empty plant name; name a plant (available: " +
                                           join(available_names(path)) + ") or " + kFixHint);
  }
  if (is_explicit_path(reference)) {
    std::error_code ec;
    if (!fs::exists(reference, ec)) throw missing_file(reference);
    return fs::path(reference);
  }
  for (const auto& folder : path.folders) {
    const fs::path candidate = folder / (reference + ".so");
    if (file_exists(candidate)) return candidate;
  }
  const std::vector<std::string> names = available_names(path);
  throw PluginError(Kind::kNotFound, "no plant named '" + reference + "' on the plugin path " +
                                         describe_folders(path) + "; available: " +
                                         (names.empty() ? std::string("(none)") : join(names)) +
                                         did_you_mean(reference, names) + "; " + kFixHint);
}

LoadedPlant load_plant_library(const fs::path& library, const ParameterSet& params) {
  const Unconfigured u = open_unconfigured(library);
  const fs::path& path = u.path;
  const std::shared_ptr<Library>& handle = u.handle;
  const PlantInfo& before = u.info;
  LoadedPlant loaded;
  loaded.path = path;
  loaded.plant = u.plant;
  configure_plant(*loaded.plant, params, before.name, path);
  loaded.info = checked_info(*loaded.plant, path, "after configuration");
  check_model(*loaded.plant, loaded.info.name, path);
  loaded.make_instance = [handle, path, params, name = before.name] {
    std::shared_ptr<Plant> plant = create_plant(handle, path);
    configure_plant(*plant, params, name, path);
    return plant;
  };
  loaded.make_configured = [handle, path, name = before.name](const ParameterSet& given) {
    std::shared_ptr<Plant> plant = create_plant(handle, path);
    configure_plant(*plant, given, name, path);
    (void)checked_info(*plant, path, "after configuration");
    check_model(*plant, name, path);
    return plant;
  };
  return loaded;
}

std::vector<ParameterSpec> plugin_parameters(const fs::path& library) {
  const Unconfigured u = open_unconfigured(library);
  std::vector<ParameterSpec> specs = guarded(
      Kind::kFactoryThrew,
      "parameters() of plant '" + u.info.name + "' threw: ", [&] { return u.plant->parameters(); });
  check_specs(specs, u.info.name, u.path);
  return specs;
}

}  // namespace smc
