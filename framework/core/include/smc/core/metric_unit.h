#pragma once
/// @file metric_unit.h
/// The unit of a metric path (metric_paths.h) from the plant's state and input units, as the
/// the "Metrics" table of docs/concepts.md defines it: what a figure's axis or a report's column
/// prints.

#include <smc/core/plant.h>
#include <string>

namespace smc {

/// The unit of the metric at `path` (a leading "metrics." is accepted) for a plant described
/// by `info`: "rad·s" for tracking.q.iae of a state q in rad, "N·m/s" for
/// chatter.inputs.u.total_variation_rate of an input u in N·m, "s" for a settling time, "Hz"
/// for chatter.cutoff_hz, "1/s" for a sign-switch rate. Products are written with "·",
/// squares with "²"; a quotient is bracketed before it is multiplied and any compound unit
/// before it is squared ("(ft/s)²·s"); x/s integrated is written x, differentiated x/s².
/// @returns "" for a dimensionless metric (a fraction, an overshoot), for a metric of the
///          sliding variables (whose unit the plant does not declare), for a state or input
///          without a declared unit ("", "-" or "1"), and for a path it does not know.
///          Never throws.
std::string metric_unit(const std::string& path, const PlantInfo& info);

/// `path` with its unit in brackets, "tracking.h.iae [ft·s]", or `path` alone when
/// metric_unit() is "": an axis label.
std::string metric_label(const std::string& path, const PlantInfo& info);

}  // namespace smc
