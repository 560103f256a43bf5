#pragma once
// Helpers of the closed-loop tests: load a shipped example with overrides and fly it.

#include <smc/plugin_loader.h>

#include <string>
#include <vector>

#include <smc/compose/config.h>
#include <smc/compose/simulate_config.h>

#include "support/real_plugins.h"

namespace smc::test {

// plants/<relative> with `overrides` applied.
inline compose::SimulationJob example_job(const std::string& relative,
                                          const std::vector<std::string>& overrides = {}) {
  compose::Config config =
      compose::Config::from_file(std::string(SMC_PROJECT_DIR) + "/plants/" + relative);
  for (const auto& o : overrides) config.apply_override(o);
  return compose::prepare_simulation(config, real_plugins());
}

// A configuration given as TOML text (plugins relative to plants/).
inline compose::SimulationJob job_from_text(const std::string& text) {
  return compose::prepare_simulation(
      compose::Config::from_string(text, "<test>", std::string(SMC_PROJECT_DIR) + "/plants"),
      real_plugins());
}

inline SimulationResult fly(const std::string& relative,
                            const std::vector<std::string>& overrides = {}) {
  return compose::run_simulation(example_job(relative, overrides));
}

inline double state_max(const SimulationResult& r, const std::string& name) {
  for (const auto& e : r.metrics.states) {
    if (e.name == name) return e.max_abs;
  }
  throw std::runtime_error("no state " + name);
}

}  // namespace smc::test
