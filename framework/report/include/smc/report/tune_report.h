#pragma once
/// @file tune_report.h
/// A tuning's tuning.json and report.md.

#include <nlohmann/json.hpp>
#include <string>

#include <smc/compose/tune_run.h>

namespace smc::compose {
struct WorstCaseSearch;
}  // namespace smc::compose

namespace smc::report {

struct ParetoSweep;

/// What `smc tune` adds to a tuning when asked: the trade-off sweep (--pareto) and the
/// worst-case rounds ([tune.worst_case]). Either may be null.
struct TuneExtras {
  const ParetoSweep* pareto = nullptr;
  const compose::WorstCaseSearch* worst_case = nullptr;
};

/// tuning.json: the variables and their values, the objective and every constraint per
/// scenario at the start and at the optimum (each realization's margins when there are
/// several), the noise seeds tuned on, what binds, the validation on fresh noise, the cliffs,
/// the warnings, the evaluations, NLopt's result codes, the seed, the sensitivity table and the
/// full history.
nlohmann::json tuning_json(const compose::TuneJob& job, const study::TuneResult& result,
                           const TuneExtras& extras = {});

/// report.md: the verdict, what binds, start against optimum per scenario and requirement, the
/// validation table (pass rates with 95% Wilson intervals) and its warnings, the cliffs, the
/// sensitivity table and how the time was spent.
std::string tuning_report(const compose::TuneJob& job, const study::TuneResult& result,
                          const TuneExtras& extras = {});

}  // namespace smc::report
