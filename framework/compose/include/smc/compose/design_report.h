#pragma once
/// @file design_report.h
/// What `smc design` prints: the design as text or as one JSON object.

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include <smc/compose/design_config.h>

namespace smc::compose {

/// The design as one JSON object (see docs/commands.md, "smc design --json").
/// @throws Error if any computed number is not finite (never passes a NaN on).
nlohmann::json design_json(const DesignJob& job);

/// `M` as an indented table titled `title`, with row and column labels (for text reports).
void print_matrix(std::ostream& out, const std::string& title, const Eigen::MatrixXd& M,
                  const std::vector<std::string>& rows, const std::vector<std::string>& cols);

/// What the schedule of `job` is on: its state's name, or "the command of <output>"; "" without
/// a schedule.
std::string schedule_variable(const DesignJob& job);

/// The readable summary printed by `smc design`.
void print_design(std::ostream& out, const DesignJob& job);

}  // namespace smc::compose
