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

struct ParetoSweep;
struct WorstCaseSearch;

/// What `smc tune` adds to a tuning when asked: the trade-off sweep (--pareto) and the
/// worst-case rounds ([tune.worst_case]). Either may be null.
struct TuneExtras {
  const ParetoSweep* pareto = nullptr;
  const WorstCaseSearch* worst_case = nullptr;
};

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

/// tuning.json: the variables and their values, the objective and every constraint per
/// scenario at the start and at the optimum (each realization's margins when there are
/// several), the noise seeds tuned on, what binds, the validation on fresh noise, the cliffs,
/// the warnings, the evaluations, NLopt's result codes, the seed, the sensitivity table and the
/// full history.
nlohmann::json tuning_json(const TuneJob& job, const study::TuneResult& result,
                           const TuneExtras& extras = {});

/// report.md: the verdict, what binds, start against optimum per scenario and requirement, the
/// validation table (pass rates with 95% Wilson intervals) and its warnings, the cliffs, the
/// sensitivity table and how the time was spent.
std::string tuning_report(const TuneJob& job, const study::TuneResult& result,
                          const TuneExtras& extras = {});

/// The tuned configuration as TOML, after a comment block on the tuning: the configuration's
/// own text (Config::text()) with each value that differs from it edited in place
/// (edit_toml()), commented with why (tuned in [min, max], the first scenario's noise seed, or
/// the `--set` / `--unset` given, which are part of what was tuned). Without a text (the
/// embedded default, a table), or when it cannot be edited in place, the whole configuration,
/// re-serialized, and the comment block says so. Either way it parses to the configuration
/// that ConfigScenarios::tuned() gives, and `smc simulate` flies it as is.
std::string tuned_toml(const TuneJob& job, const study::TuneResult& result);

/// One line on the result: "feasible: objective 0.0123 (start 0.0456) at reaching.rho = 3.2,
/// ..." or "no feasible point found: ... binds".
std::string tuning_verdict(const TuneJob& job, const study::TuneResult& result);

/// Writes tuned.toml, tuning.json, report.md, convergence.png and, per scenario,
/// scenarios/<name>/ (trajectory.csv, summary.json and figures of the tuned controller) into
/// `dir`, all at once (staged, then renamed); with a sweep, pareto.csv and pareto.png too.
/// `force` replaces a non-empty folder.
/// @returns notes on figures that could not be drawn.
std::vector<std::string> write_tuning(const std::filesystem::path& dir, bool force,
                                      const TuneJob& job, const study::TuneResult& result,
                                      const TuneExtras& extras = {});

}  // namespace smc::compose
