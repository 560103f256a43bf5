#pragma once
/// @file truth_config.h
/// The nominal model and the truth, kept apart. The design, the trim and the linearization use
/// the plant configured with [plant.params]: the nominal model. The simulator flies the truth:
/// the same plugin configured with [plant.params] and then [plant.truth], a table of the
/// parameters in which the truth differs. A study that names a plant parameter perturbs the
/// truth only (its key becomes `plant.truth.*`), unless it says it redesigns.

#include <smc/core/parameters.h>
#include <smc/core/plant.h>
#include <smc/plugin_loader.h>
#include <smc/study/flights.h>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <smc/compose/config.h>

namespace smc::compose {

/// The plant a configuration flies.
struct TruthPlant {
  /// The nominal plant itself when [plant.truth] is absent or empty; otherwise a plant of the
  /// same library configured with the nominal parameters and then the truth's.
  std::shared_ptr<Plant> plant;
  ParameterSet overrides;  ///< The parameters [plant.truth] gives (empty: the truth is nominal).
};

/// The truth of [plant] (`plant` is that section) for the loaded nominal plant.
/// @throws UnknownKeyError for a key that is not a parameter of the plant (with the nearest);
///         ConfigError located at the key the plant refuses, or when the truth would have other
///         states or inputs than the nominal model.
TruthPlant load_truth_plant(const Section& plant, const LoadedPlant& nominal);

using study::StudyDesign;

/// "designed once on the nominal model; the truth varies" or "redesigned on each perturbed
/// model (the design knows the perturbation)".
std::string describe(StudyDesign design);
/// "nominal" or "redesigned": the per-row word of samples.csv and compare.json.
std::string row_word(StudyDesign design);

/// The key a study sets for `key`: `plant.params.X...` becomes `plant.truth.X...` unless the
/// study redesigns; any other key is returned as it is.
std::string study_key(const std::string& key, StudyDesign design);

/// True for a key of the truth (`plant.truth.*`).
bool is_truth_key(const std::string& key);

/// Refuses a study that designs once on the nominal model but whose design reads the truth
/// ([uncertainty] from_truth = true) while it varies the truth: each sample's design would
/// know its perturbation.
/// @throws ConfigError starting with `where`, naming both fixes.
void check_nominal_study(const Config& config, const std::vector<std::string>& keys,
                         StudyDesign design, const std::string& where);

}  // namespace smc::compose
