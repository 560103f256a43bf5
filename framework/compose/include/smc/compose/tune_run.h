#pragma once
/// @file tune_run.h
/// `smc tune` as a library call: a configuration with [tune] → the tuned point, its report
/// and its files. The CLI and the coming comparison and Python bindings call these.

#include <smc/study/tune.h>
#include <atomic>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <smc/compose/config.h>
#include <smc/compose/tune_config.h>
#include <smc/compose/tune_scenarios.h>

namespace smc::compose {

/// A tuning as configured, every name checked and every scenario prepared.
struct TuneJob {
  std::string config_source;
  std::string title;
  std::shared_ptr<const Config> config;  ///< The configuration as read.
  PluginSearchPath path;
  TuneSetup setup;
  std::shared_ptr<const ConfigScenarios> scenarios;
  std::vector<std::string> constraint_names;   ///< study::constraint_names(setup.spec).
  std::vector<std::filesystem::path> plugins;  ///< The plugin libraries it loads (canonical).
};

/// Validates [tune] of `config` and prepares its scenarios. `seed` and `threads`, when given,
/// replace [tune] seed and the machine's thread count.
/// @throws ConfigError (located), PluginError, DesignError as prepare_simulation() does;
///         ConfigError for noise_realizations > 1 when no scenario has [simulation.noise].
TuneJob prepare_tune(const Config& config, const PluginSearchPath& path,
                     std::optional<std::uint64_t> seed = std::nullopt, std::size_t threads = 0);

/// Runs the search. Stopped by `stop`, it returns the best point so far with `complete` false
/// ([tune] max_time ends it as a budget does, complete).
/// The scenarios of each point fly on `runner` (default: the job's threads); the result is
/// the same wherever they flew.
study::TuneResult run_tune(const TuneJob& job, const study::TuneObserver& observer = {},
                           const std::atomic<bool>* stop = nullptr, const Runner* runner = nullptr);

/// The task that run_tune()'s runner evaluates: study::score_task() of the job's spec and
/// scenarios. The job must outlive it.
Runner::Task tune_task(const TuneJob& job);

/// One line on the result: "feasible: objective 0.0123 (start 0.0456) at reaching.rho = 3.2,
/// ..." or "no feasible point found: ... binds".
std::string tuning_verdict(const TuneJob& job, const study::TuneResult& result);

}  // namespace smc::compose
