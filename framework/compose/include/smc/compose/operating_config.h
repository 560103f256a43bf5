#pragma once
/// @file operating_config.h
/// [plant.trim] and [schedule]: the point a design is about, and the design points of a gain
/// schedule, read from a configuration with their errors located.

#include <smc/core/gain_schedule.h>
#include <smc/core/operating_model.h>
#include <smc/core/plant.h>
#include <smc/core/trim.h>
#include <smc/study/problem.h>
#include <optional>
#include <string>
#include <vector>

#include <smc/compose/config.h>

namespace smc::compose {

/// [plant.trim] as a trim specification: every key but `start` fixes the state or input it
/// names; [plant.trim.start] gives initial guesses of free ones. None when the table is absent.
/// @throws UnknownKeyError for a name that is neither a state nor an input (with the nearest),
///         ConfigError for a value that is not a finite number.
std::optional<TrimSpec> read_trim(const Section& trim, const PlantInfo& info);

/// The operating model of `plant`: its own operating point and model, or the trim of `spec`
/// and the truth linearized there.
/// @throws ConfigError located at [plant.trim] for a specification the plant cannot trim
///         (counts, limits), DesignError (located there too) when no equilibrium is found.
OperatingModel configured_operating_model(const Section& trim, const Plant& plant,
                                          const std::optional<TrimSpec>& spec);

/// [schedule]: `variable` (a state name, or "reference" for the tracked output's command) and
/// `points`, an array of complete trim conditions (their fixed values are their own; their
/// guesses default to [plant.trim.start]'s). None when absent.
/// @throws ConfigError naming the key: an unknown variable, fewer than two points, a point
///         whose keys are not states or inputs, "reference" without a tracked output.
std::optional<study::ScheduleSpec> read_schedule(const Section& schedule, const Section& trim,
                                                 const PlantInfo& info,
                                                 const std::vector<std::string>& tracked);

/// Trims every point of `problem.schedule` on `plant`, errors located at [schedule] (a point
/// that cannot be trimmed, points not sorted by the scheduling variable).
/// @throws ConfigError, DesignError.
std::vector<ScheduledDesign> configured_schedule_points(const Section& schedule,
                                                        const study::Problem& problem,
                                                        const Plant& plant);

}  // namespace smc::compose
