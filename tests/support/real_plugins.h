#pragma once
// The search path of the plugins this build made: the one folder SMC_REAL_PLUGIN_DIR, which
// each test target that loads them defines.

#include <smc/plugin_loader.h>

namespace smc::test {

inline PluginSearchPath real_plugins() {
  PluginSearchPath path;
  path.folders = {SMC_REAL_PLUGIN_DIR};
  return path;
}

}  // namespace smc::test
