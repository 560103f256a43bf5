#pragma once
/// @file operating_report.h
/// The operating point, a trim and a gain schedule in reports: `smc trim`, `smc design` and
/// summary.json.

#include <smc/core/gain_schedule.h>
#include <smc/core/operating_model.h>
#include <smc/core/plant.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include <smc/compose/trim_config.h>

namespace smc::report {

/// `M` as an indented table titled `title`, with row and column labels (for text reports).
void print_matrix(std::ostream& out, const std::string& title, const Eigen::MatrixXd& M,
                  const std::vector<std::string>& rows, const std::vector<std::string>& cols);

/// {"x": {state: value}, "u": {input: value}, "trimmed": bool} and, when trimmed, "free",
/// "residual" (by state), "residual_norm", "tolerance" and "evaluations".
nlohmann::json operating_point_json(const OperatingModel& operating, const PlantInfo& info);

/// The point (and the trim's residual) as indented text lines.
void print_operating_point(std::ostream& out, const OperatingModel& operating,
                           const PlantInfo& info);

/// {"variable", "points": [{sigma, operating_point, G, L, F, sliding_poles,
/// closed_loop_poles_linear}], "warnings"}.
nlohmann::json schedule_json(const std::vector<ScheduledDesign>& points,
                             const std::vector<std::string>& warnings, const std::string& variable,
                             const PlantInfo& info);

/// The schedule as a text table, one line per design point, then its warnings.
void print_schedule(std::ostream& out, const std::vector<ScheduledDesign>& points,
                    const std::vector<std::string>& warnings, const std::string& variable,
                    const PlantInfo& info);

/// What `smc trim` prints: the point, the residual, and the linear model there (A, B, its
/// eigenvalues).
void print_trim(std::ostream& out, const OperatingModel& operating, const PlantInfo& info);

/// `smc trim --json`: operating_point_json() with "A", "B" and "eigenvalues".
nlohmann::json trim_json(const OperatingModel& operating, const PlantInfo& info);

/// What `smc trim` prints for `job`: each condition's title, then print_trim() of it, a blank
/// line between conditions.
void print_trim_job(std::ostream& out, const compose::TrimJob& job);

/// `smc trim --json` for `job`: trim_json() of each condition with its "condition" (title);
/// that object alone when there is one condition, else the array of them.
nlohmann::json trim_job_json(const compose::TrimJob& job);

}  // namespace smc::report
