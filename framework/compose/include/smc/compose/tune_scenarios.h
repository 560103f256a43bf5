#pragma once
/// @file tune_scenarios.h
/// The scenarios of [tune], flown from the configuration: each is the base configuration with
/// its overrides, prepared once and flown at the tuned keys' values by ConfigFlights
/// (config_flights.h), which takes the short route for component and plant parameters. A
/// flight computes the spectral chatter metric only when the objective or a constraint reads
/// it. A scenario with [simulation.noise] is flown on noise realizations: realization 0 on its
/// own seed, realization r on realization_seed(its seed, r).

#include <smc/study/tune.h>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <smc/compose/config.h>
#include <smc/compose/config_flights.h>
#include <smc/compose/simulate_config.h>
#include <smc/study/flights.h>

#include <smc/compose/tune_config.h>

namespace smc::compose {

using study::noise_seed;

/// The noise seed of realization `realization` of a scenario whose own seed is `seed` (below
/// 2^53): `seed` itself for realization 0, then seed + r · an odd constant, modulo 2^53, so
/// that no two realizations of a scenario (r < 2^53) share a seed.
std::int64_t realization_seed(std::int64_t seed, std::size_t realization);

/// The scenarios of a TuneSetup.
class ConfigScenarios : public study::Scenarios {
 public:
  /// Prepares every scenario and checks every variable on each: the key must be numeric (or
  /// absent, for a key the configuration accepts), and the configuration with it at its start
  /// must be valid.
  /// @throws ConfigError naming the scenario (tune.scenarios[i]) or variable
  ///         (tune.variables[i]) and the problem: an unknown key (with the nearest), a key
  ///         that is not a number, a scenario overriding an unknown key; PluginError,
  ///         DesignError as prepare_simulation() does.
  ConfigScenarios(const Config& config, const TuneSetup& setup, const PluginSearchPath& path);

  std::size_t size() const override { return scenarios_.size(); }
  std::string name(std::size_t k) const override { return scenarios_[k].name; }
  /// True when scenario k has [simulation.noise].
  bool noisy(std::size_t k) const override { return scenarios_.at(k).flights.noisy(); }
  /// Flies scenario k on its noise seed's realization (realization_seed()).
  study::Flight fly(std::size_t k, const std::vector<double>& values,
                    std::size_t realization) const override;
  /// Realization 0: scenario k on its own noise seed, as `smc simulate` flies it.
  study::Flight fly(std::size_t k, const std::vector<double>& values) const {
    return fly(k, values, 0);
  }
  /// Scenario k's noise seed on `realization` (none without noise).
  std::optional<std::int64_t> seed(std::size_t k, std::size_t realization) const;

  /// Scenario k's configuration with the variables at `values`.
  Config config_at(std::size_t k, const std::vector<double>& values) const;
  /// Scenario k prepared with the variables at `values`, to fly with its trajectory.
  /// @throws as prepare_simulation() does.
  SimulationJob job_at(std::size_t k, const std::vector<double>& values) const;
  /// The base configuration (no scenario's overrides) with the variables at `values`, and the
  /// noise seed of the first scenario: it flies as that scenario when it overrides nothing else.
  Config tuned(const std::vector<double>& values) const;
  /// Scenario k as prepared.
  const SimulationJob& job(std::size_t k) const { return scenarios_[k].flights.job(); }
  /// True when points are flown by the short route on every scenario.
  bool direct() const;

 private:
  struct Scenario {
    std::string name;
    ConfigFlights flights;
    std::optional<std::int64_t> seed;  // Of realization 0, when noisy.
  };

  Config base_;
  std::vector<std::string> keys_;
  std::vector<Scenario> scenarios_;
  PluginSearchPath path_;
};

}  // namespace smc::compose
