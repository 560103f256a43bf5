#pragma once
/// @file offset_hint.h
/// Why a run ends off its held command, and what would remove the offset: the console's and
/// summary.json's answer to "NOT SETTLED: q1 is up to 0.03 rad off".

#include <smc/core/unmodelled_term.h>
#include <smc/core/verdict.h>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <smc/compose/simulate_config.h>

namespace smc::report {

/// The diagnosis of a steady offset (Settling::steady_offset).
struct OffsetHint {
  std::string output;   ///< The tracked output that ends off (the first such).
  double offset = 0.0;  ///< Its final error e = y − r (signed), in its unit.
  /// The term the design's linear model leaves out, over the final window; none when the run
  /// kept no trajectory or the model has no regular form.
  std::optional<UnmodelledTerm> term;
  std::string cause;                  ///< One sentence, with the numbers.
  std::vector<std::string> remedies;  ///< What to do, most direct first.
};

/// The diagnosis, when `verdict` is a steady offset of a completed run; none otherwise.
/// Never throws for a run that `judge` accepted.
std::optional<OffsetHint> offset_hint(const compose::SimulationJob& job,
                                      const SimulationResult& result, const Verdict& verdict);

/// summary.json's `verdict.offset`: output, offset, unmatched_share, the unmodelled term per
/// state, the input that cancels its matched part, cause and remedies.
nlohmann::json offset_json(const OffsetHint& hint, const PlantInfo& info);

}  // namespace smc::report
