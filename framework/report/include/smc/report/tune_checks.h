#pragma once
/// @file tune_checks.h
/// What `smc tune` says about the tuned point beyond the search: its validation on fresh
/// noise (pass rates with 95% Wilson intervals), the cliffs next to it, and the constraint
/// that binds, as JSON, Markdown and plain warnings.

#include <smc/study/tune.h>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <smc/compose/tune_run.h>

namespace smc::report {

/// The pass rate of `passed` of `flights` at or above which a validation is not flagged.
inline constexpr double kValidationPassRate = 0.95;

/// A flip whose neighbour misses the bound by more than this (relative to it) is steep: a
/// cliff, not just an active constraint crossed a step past the optimum.
inline constexpr double kSteepMiss = 0.1;

/// tuning.json "validation": per scenario the flights, whether they are fresh noise or the one
/// deterministic flight of a scenario without noise, the flights that met every constraint
/// and each constraint, each with its rate and 95% Wilson interval, and the warnings; null
/// when there was no validation (validation_realizations = 0, or the search stopped).
nlohmann::json validation_json(const compose::TuneJob& job, const study::TuneResult& result);

/// tuning.json "cliffs": the neighbours flown and every constraint that flips at one; null
/// when the check did not run.
nlohmann::json cliffs_json(const compose::TuneJob& job, const study::TuneResult& result);

/// tuning.json "binding": the constraint with the least slack and its scenario, or null when
/// every constraint has more than 1% slack.
nlohmann::json binding_json(const compose::TuneJob& job, const study::TuneResult& result);

/// report.md's sections on the validation, the cliffs and what binds ("" for one not run).
std::string validation_markdown(const compose::TuneJob& job, const study::TuneResult& result);
std::string cliffs_markdown(const compose::TuneJob& job, const study::TuneResult& result);
std::string binding_markdown(const compose::TuneJob& job, const study::TuneResult& result);

/// One line per finding the user must not miss: a scenario that passes fewer than 95% of its
/// fresh realizations ("tuned on 1 realization, passes 'dB25' on 13 of 20 fresh ones: overfit;
/// raise noise_realizations"), each steep flip (kSteepMiss), and one line naming every
/// constraint that flips by less (it has no margin at the optimum).
std::vector<std::string> tuning_warnings(const compose::TuneJob& job,
                                         const study::TuneResult& result);

}  // namespace smc::report
