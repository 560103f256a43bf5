#pragma once
/// @file flight.h
/// One flight of a study, and how a tuner's scenario scored at a point: what the study loops
/// (tune.h, flights.h) pass around and score_codec.h sends between processes.

#include <smc/core/simulation.h>
#include <smc/core/verdict.h>
#include <optional>
#include <string>
#include <vector>

namespace smc::study {

/// One flight as a study sees it.
struct Flight {
  std::string failure;  ///< Why the scenario could not be built or designed; empty when flown.
  SimulationResult result;
  Settling settling;
  /// A fingerprint of the gains flown (16 hex digits), equal for equal designs; empty when the
  /// flight has none to give (it failed before its controller was made).
  std::string design;
};

/// How one scenario scored at a point.
struct ScenarioScore {
  std::string name;
  std::string failure;  ///< Not designed, or not completed (with the reason); empty if flown.
  double objective = 0.0;
  std::vector<std::optional<double>> terms;   ///< Each objective metric (none if undefined).
  std::vector<std::optional<double>> values;  ///< Each constraint's metric.
  std::vector<double> margins;  ///< Each constraint (completed, bounds, settled), ≤ 0 when met.
  Settling settling;
};

}  // namespace smc::study
