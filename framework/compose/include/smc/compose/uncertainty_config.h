#pragma once
/// @file uncertainty_config.h
/// [uncertainty]: ΔA, ΔB declared or taken from the truth, and the matched disturbance.

#include <smc/core/operating_model.h>
#include <smc/core/plant.h>
#include <smc/core/uncertainty.h>
#include <optional>
#include <string>

#include <smc/compose/config.h>

namespace smc::compose {

/// The bounds of [uncertainty] for the design about `operating` (none when it is absent);
/// `origin` says how ΔA, ΔB were given. @throws ConfigError at the offending key.
std::optional<UncertaintyBounds> read_uncertainty(const Section& u, const Plant& truth_plant,
                                                  const OperatingModel& operating,
                                                  std::string& origin);

}  // namespace smc::compose
