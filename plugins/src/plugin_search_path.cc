#include <smc/plugin_loader.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <system_error>

#include <boost/dll/runtime_symbol_info.hpp>

namespace smc {

namespace fs = std::filesystem;

PluginSearchPath PluginSearchPath::from_environment(const fs::path& own_folder) {
  PluginSearchPath path;
  auto add = [&](fs::path folder) {
    folder = folder.lexically_normal();
    if (std::find(path.folders.begin(), path.folders.end(), folder) == path.folders.end()) {
      path.folders.push_back(std::move(folder));
    }
  };
  if (const char* env = std::getenv("SMC_PLUGIN_PATH")) {
    std::stringstream entries(env);
    std::string entry;
    // An empty entry would mean the working directory in PATH-like variables: skip it.
    while (std::getline(entries, entry, ':')) {
      if (entry.empty()) continue;
      std::error_code ec;
      const fs::path absolute = fs::absolute(entry, ec);
      add(ec ? fs::path(entry) : absolute);
    }
  }
  boost::dll::fs::error_code ec;
  const boost::dll::fs::path program = boost::dll::program_location(ec);
  if (!own_folder.empty()) {
    add(own_folder);
  } else if (!ec && !program.empty()) {
    add(fs::path(program.string()).parent_path() / ".." / "lib" / "smc" / "plugins");
  }
#ifdef SMC_INSTALLED_PLUGIN_DIR
  add(fs::path(SMC_INSTALLED_PLUGIN_DIR));
#endif
  return path;
}

}  // namespace smc
