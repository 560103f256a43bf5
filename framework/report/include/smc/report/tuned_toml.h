#pragma once
/// @file tuned_toml.h
/// The tuned configuration as TOML, edited in place.

#include <smc/study/tune.h>
#include <string>

#include <smc/compose/tune_run.h>

namespace smc::report {

/// The tuned configuration as TOML, after a comment block on the tuning: the configuration's
/// own text (Config::text()) with each value that differs from it edited in place
/// (edit_toml()), commented with why (tuned in [min, max], the first scenario's noise seed, or
/// the `--set` / `--unset` given, which are part of what was tuned). Without a text (the
/// embedded default, a table), or when it cannot be edited in place, the whole configuration,
/// re-serialized, and the comment block says so. Either way it parses to the configuration
/// that ConfigScenarios::tuned() gives, and `smc simulate` flies it as is.
std::string tuned_toml(const compose::TuneJob& job, const study::TuneResult& result);

}  // namespace smc::report
