#pragma once
/// @file montecarlo_run.h
/// A configuration with [montecarlo] → a Monte Carlo study (study::MonteCarloSpec) on the
/// configuration prepared once. study::run_samples() flies it and
/// study::montecarlo_statistics() reads the samples; report/montecarlo_files.h writes them.

#include <smc/study/montecarlo.h>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <smc/compose/config.h>
#include <smc/compose/config_flights.h>
#include <smc/compose/montecarlo_config.h>

namespace smc::compose {

/// A Monte Carlo run as configured.
struct MonteCarloJob {
  std::string config_source;
  std::string title;
  std::shared_ptr<const Config> config;
  PluginSearchPath path;
  MonteCarloSetup setup;
  /// What a sample flies: the configuration at the sampled keys' values (also spec.flights).
  std::shared_ptr<const ConfigFlights> flights;
  /// The study: the sampler built from setup.plan, the flights, the metrics and requirements.
  study::MonteCarloSpec spec;
  /// study::requirement_names(spec.requirements): "settled" (when required), each bound's text.
  std::vector<std::string> requirements;
};

/// Reads [montecarlo], prepares the configuration and checks every key at the first sample's
/// values and every metric path. `samples` and `seed` replace [montecarlo]'s own; `threads`
/// (0: the machine's) is the default runner's.
/// @throws ConfigError (located) for a bad [montecarlo] or a key the configuration does not
///         take as a number (with the nearest), and as prepare_simulation() does.
MonteCarloJob prepare_montecarlo(const Config& config, const PluginSearchPath& path,
                                 std::optional<std::size_t> samples = std::nullopt,
                                 std::optional<std::uint64_t> seed = std::nullopt,
                                 std::size_t threads = 0);

/// The plugin libraries the job loads (canonical paths): what every rank must have alike.
std::vector<std::filesystem::path> plugin_files(const MonteCarloJob& job);

}  // namespace smc::compose
