#include "config_input.h"

#include <mutex>

#include <smc/base/error.h>
#include <smc/process_plants.h>
#include <optional>

#include "config_overrides.h"
#include "convert.h"

#include <smc/compose/config_json.h>
#include <smc/compose/design_config.h>

namespace smc::python {

namespace {

std::mutex& folder_mutex() {
  static std::mutex mutex;
  return mutex;
}

std::filesystem::path& plugin_folder() {
  static std::filesystem::path folder;
  return folder;
}

}  // namespace

std::filesystem::path working_directory() {
  std::error_code ec;
  const std::filesystem::path cwd = std::filesystem::current_path(ec);
  return ec ? std::filesystem::path(".") : cwd;
}

compose::Config read_config(const std::string& kind, py::handle payload, py::handle overrides) {
  compose::Config config = [&] {
    if (kind == "default") return compose::load_config("", {});
    if (kind == "file") return compose::load_config(payload.cast<std::string>(), {});
    if (kind == "text") {
      return compose::Config::from_string(payload.cast<std::string>(), "<TOML string>",
                                          working_directory());
    }
    if (kind == "dict") {
      return compose::Config::from_json(to_json(payload, ""), "<dict>", working_directory());
    }
    throw InvalidArgument("unknown configuration kind '" + kind + "'");
  }();
  if (!overrides.is_none()) apply_overrides(config, overrides);
  return config;
}

std::size_t study_threads(const compose::Config& config, std::size_t threads) {
  const std::optional<std::string> reference = compose::string_at(config, "plant.plugin");
  return reference && is_process_reference(*reference) ? 1 : threads;
}

PluginSearchPath search_path() {
  const std::lock_guard<std::mutex> lock(folder_mutex());
  return PluginSearchPath::from_environment(plugin_folder());
}

void set_plugin_folder(const std::filesystem::path& folder) {
  const std::lock_guard<std::mutex> lock(folder_mutex());
  plugin_folder() = folder;
}

}  // namespace smc::python
