#pragma once
/// @file design_config.h
/// Configuration → a finished design: loads the plant, builds the designer, runs the chain.

#include <smc/design.h>
#include <smc/plugin_loader.h>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "compose/config.h"

namespace smc::compose {

/// A design as configured and computed.
struct DesignJob {
  std::string config_source;  ///< File name, or "<embedded default>".
  LoadedPlant plant;
  std::string reaching_law;  ///< "unit_vector".
  double rho = 0.0;
  std::string smoothing;  ///< "unit_vector_delta" or "none".
  double delta = 0.0;
  DesignOptions options;
  Design design;
  std::string uncertainty_origin;  ///< How ΔA, ΔB were declared, if at all.
  nlohmann::json config;           ///< The full configuration used, overrides applied.
};

/// The top-level sections a design configuration may have.
const std::vector<std::string>& design_sections();

/// Validates `config`, loads and configures the plant, and runs the design chain.
/// @throws ConfigError (with location) for bad configuration, PluginError for plugin
///         failures, DesignError/CareError when the design is impossible.
DesignJob run_design(const Config& config, const PluginSearchPath& path);

/// The TOML text of the embedded default: the paper's example 2 on the aircraft plant.
const char* default_design_config();

}  // namespace smc::compose
