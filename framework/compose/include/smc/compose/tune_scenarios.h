#pragma once
/// @file tune_scenarios.h
/// The scenarios of [tune], flown from the configuration: each is the base configuration with
/// its overrides, prepared once (the plugin loaded and checked once). A point sets the tuned
/// keys; when every key is a parameter of the surface designer, the reaching law or the
/// smoothing, the flight redesigns and flies on the prepared plant directly, otherwise it
/// re-reads the configuration with the keys set. Both routes are checked to agree bit for bit
/// before the search starts. A flight computes the spectral chatter metric only when the
/// objective or a constraint reads it.

#include <smc/study/tune.h>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <smc/compose/config.h>
#include <smc/compose/simulate_config.h>
#include <smc/compose/tune_config.h>

namespace smc::compose {

/// The noise seed of scenario `scenario` of a tuning seeded with `seed` (below 2^53): every
/// scenario with [simulation.noise] and no seed of its own flies this one, so scenarios see
/// different noise, and the same noise for a seed whatever the thread count.
std::int64_t noise_seed(std::uint64_t seed, std::size_t scenario);

/// `config` with each (key, value) of `settings` set, prepared and flown metrics only (the
/// spectral chatter metric when `spectral`). Any failure is the flight's `failure`.
study::Flight fly_configuration(Config config,
                                const std::vector<std::pair<std::string, double>>& settings,
                                const PluginSearchPath& path, bool spectral);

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
  study::Flight fly(std::size_t k, const std::vector<double>& values) const override;

  /// Scenario k's configuration with the variables at `values`.
  Config config_at(std::size_t k, const std::vector<double>& values) const;
  /// Scenario k prepared with the variables at `values`, to fly with its trajectory.
  /// @throws as prepare_simulation() does.
  SimulationJob job_at(std::size_t k, const std::vector<double>& values) const;
  /// The base configuration (no scenario's overrides) with the variables at `values`, and the
  /// noise seed of the first scenario: it flies as that scenario when it overrides nothing else.
  Config tuned(const std::vector<double>& values) const;
  /// Scenario k as prepared.
  const SimulationJob& job(std::size_t k) const { return scenarios_[k].job; }
  /// True when points are flown directly on the prepared plants.
  bool direct() const { return direct_; }

 private:
  struct Scenario {
    std::string name;
    Config config;
    SimulationJob job;
  };
  struct Key {
    std::string group;      // "surface", "reaching" or "smoothing" (direct route only)
    std::string parameter;  // "lambda"
    std::vector<std::size_t> index;
  };
  study::Flight fly_direct(const Scenario& s, const std::vector<double>& values) const;
  study::Flight fly_config(const Scenario& s, const std::vector<double>& values) const;

  Config base_;
  std::vector<std::string> keys_;
  std::vector<Key> parsed_;
  std::vector<Scenario> scenarios_;
  bool direct_ = false;
  bool spectral_ = false;  // Some objective or constraint reads high_frequency_fraction.
  PluginSearchPath path_;
};

}  // namespace smc::compose
