#pragma once
/// @file design_report.h
/// What `smc design` prints: the design as text or as one JSON object.

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include <smc/compose/design_config.h>

#include <smc/report/operating_report.h>

namespace smc::report {

/// The design as one JSON object (see docs/commands.md, "smc design --json").
/// @throws Error if any computed number is not finite (never passes a NaN on).
nlohmann::json design_json(const compose::DesignJob& job);

/// The readable summary printed by `smc design`.
void print_design(std::ostream& out, const compose::DesignJob& job);

}  // namespace smc::report
