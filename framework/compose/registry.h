#pragma once
/// @file registry.h
/// Name → factory registries for the composable parts. An unknown name lists the known ones.

#include <smc/linear_model.h>
#include <smc/surface_designer.h>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "compose/config.h"

namespace smc::compose {

/// Builds a designer from its [surface] section for a given plant.
struct DesignerEntry {
  std::string summary;            ///< One line for help texts.
  std::vector<std::string> keys;  ///< Keys of [surface] it reads besides `designer`.
  std::function<std::unique_ptr<SurfaceDesigner>(const Section&, const LinearModel&)> make;
};

/// Every registered surface designer by name ("lqr", "pole_placement").
const std::map<std::string, DesignerEntry>& designer_registry();

/// Reaching laws the design chain synthesizes, by name, with a summary.
const std::map<std::string, std::string>& reaching_law_registry();

/// Smoothing schemes of the discontinuous primitive, by name, with a summary.
const std::map<std::string, std::string>& smoothing_registry();

/// Names of a registry, sorted.
template <typename Map>
std::vector<std::string> names_of(const Map& registry) {
  std::vector<std::string> out;
  for (const auto& [name, _] : registry) out.push_back(name);
  return out;
}

/// Builds the designer named in `surface` (key `designer`, default "lqr").
/// @throws ConfigError for an unknown designer (listing the available ones) or bad keys.
std::unique_ptr<SurfaceDesigner> make_designer(const Section& surface, const LinearModel& model);

}  // namespace smc::compose
