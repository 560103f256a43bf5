#pragma once
/// @file registry.h
/// Name → factory registries for the composable parts. An unknown name lists the known ones.

#include <smc/linear_model.h>
#include <smc/reaching_law.h>
#include <smc/smoothing.h>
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

/// Makes fresh instances of one configured reaching law.
using LawFactory = std::function<std::unique_ptr<ReachingLaw>()>;

/// Parses a reaching law's [reaching] section for m sliding variables into a factory. Every
/// value is checked (the law is built once) before the factory is returned.
struct ReachingLawEntry {
  std::string summary;            ///< One line for help texts.
  std::vector<std::string> keys;  ///< Keys of [reaching] it reads besides `law`, `nonlinear_on`.
  std::function<LawFactory(const Section&, Eigen::Index m)> make;
};

/// Every registered reaching law by name (unit_vector, constant_rate, exponential, power_rate,
/// super_twisting).
const std::map<std::string, ReachingLawEntry>& reaching_law_registry();

/// Builds a smoothing scheme from its width (the [smoothing] key `delta`).
struct SmoothingEntry {
  std::string summary;
  bool takes_width = true;     ///< False for "none".
  bool zero_width_ok = false;  ///< True for unit_vector_delta (δ = 0 is the exact law).
  std::function<std::unique_ptr<Smoothing>(double width)> make;
};

/// Every registered smoothing scheme by name (none, unit_vector_delta, saturation, tanh).
const std::map<std::string, SmoothingEntry>& smoothing_registry();

/// Reads a per-channel value: a number (the same for every channel) or an array of m numbers.
/// @throws ConfigError otherwise.
Eigen::VectorXd per_channel(const Section& section, const std::string& key, Eigen::Index m);

/// Λ3* from [reaching] lambda: m diagonal entries or an m×m matrix, checked Hurwitz.
/// @throws ConfigError naming the key and the fix.
Eigen::MatrixXd lambda3_star(const Section& reaching, const LinearModel& model);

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
