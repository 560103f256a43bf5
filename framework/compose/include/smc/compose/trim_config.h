#pragma once
/// @file trim_config.h
/// What `smc trim` solves, read from a configuration: the plant, and the equilibrium of
/// [plant.trim] and of each [schedule] point with the linear model there.

#include <smc/core/operating_model.h>
#include <smc/plugin_loader.h>
#include <string>
#include <vector>

#include <smc/compose/config.h>

namespace smc::compose {

/// One condition trimmed: where it was asked for, and the point and model found.
struct TrimCondition {
  std::string title;  ///< "[plant.trim]" or "[schedule] point k" (from 1).
  OperatingModel point;
};

/// Every condition a configuration asks to trim, on its nominal plant.
struct TrimJob {
  LoadedPlant plant;  ///< The nominal plant of [plant] and [plant.params].
  std::vector<TrimCondition>
      conditions;  ///< [plant.trim] (when given), then each [schedule] point.
};

/// Loads the plant of `config` and trims [plant.trim], when given, and every [schedule] point
/// (whose start guesses default to [plant.trim.start]'s).
/// @throws ConfigError located at the offending key: a section that is not a design section,
///         no [plant], neither [plant.trim] nor [schedule], a [plant.trim] or [schedule] key
///         that is not a state or input; PluginError from loading the plant; DesignError
///         (located at its table) when no equilibrium is found.
TrimJob prepare_trim(const Config& config, const PluginSearchPath& path);

}  // namespace smc::compose
