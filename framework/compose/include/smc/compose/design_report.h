#pragma once
/// @file design_report.h
/// What `smc design` prints: the design as text or as one JSON object.

#include <nlohmann/json.hpp>
#include <ostream>

#include <smc/compose/design_config.h>

namespace smc::compose {

/// The design as one JSON object (see README, "smc design --json").
/// @throws Error if any computed number is not finite (never passes a NaN on).
nlohmann::json design_json(const DesignJob& job);

/// The readable summary printed by `smc design`.
void print_design(std::ostream& out, const DesignJob& job);

}  // namespace smc::compose
