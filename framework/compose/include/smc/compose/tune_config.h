#pragma once
/// @file tune_config.h
/// [tune] of a configuration → the tuning problem (study/tune.h) and its scenarios, every
/// name checked against the plant and the metrics before anything flies.

#include <smc/study/tune.h>
#include <string>
#include <vector>

#include <smc/compose/config.h>
#include <smc/compose/simulate_config.h>
#include <smc/compose/truth_config.h>

namespace smc::compose {

/// One scenario: overrides of the base configuration, by dotted key.
struct TuneScenario {
  std::string name;
  std::string where;  ///< "tune.scenarios[2]", for messages.
  toml::table set;    ///< Dotted key (one TOML key, quoted) → value; plant.params.* keys are
                      ///< plant.truth.* unless the scenario redesigns.
  StudyDesign design = StudyDesign::kNominal;  ///< Its `redesign`, or [tune] redesign.
};

/// One uncertain parameter of [tune.worst_case]: a key and its range.
struct UncertainParameter {
  std::string key;
  double lower = 0.0;
  double upper = 0.0;
  StudyDesign design = StudyDesign::kNominal;  ///< [tune] redesign: the key's meaning.
};

/// [tune.worst_case]: the box the worst-case search explores, and its budgets.
struct WorstCaseSpec {
  std::vector<UncertainParameter> box;  ///< Empty: no worst-case search.
  int evaluations = 60;                 ///< Flights of each search of the box.
  int rounds = 3;                       ///< At most this many scenarios added.
};

/// [tune] as read.
struct TuneSetup {
  study::TuneSpec spec;
  std::vector<TuneScenario> scenarios;  ///< One "nominal" without overrides when none given.
  std::string objective_origin;         ///< How the objective was chosen, in words.
  std::string constraints_origin;       ///< "[tune] constraints" or "[requirements]".
  WorstCaseSpec worst_case;
};

/// The default objective: Σ over the inputs of chatter.inputs.<u>.total_variation_rate divided
/// by the input's range (input_max − input_min), or by 1 where the range is not finite.
std::vector<study::ObjectiveTerm> default_objective(const PlantInfo& info);

/// Reads [tune] of `config`, whose run without tuning is `base` (prepared from it). A variable
/// without `start` starts from its configured value when that lies within its bounds (else
/// from the middle of its range). Metric
/// paths are checked against the metrics this plant's runs have, the optimizer's options
/// against NLopt. Variables and scenarios are checked by ConfigScenarios (tune_scenarios.h),
/// which flies them.
/// @throws ConfigError located at the offending key: no [tune], an unknown key, a bad bound,
///         an unknown metric (with the nearest path), an algorithm NLopt does not have, an
///         empty scenario list, ...
TuneSetup read_tune(const Config& config, const SimulationJob& base);

}  // namespace smc::compose
