#pragma once
/// @file design_fingerprint.h
/// Which gains a flight flew, as 16 hex digits: the per-row proof of a study that its samples
/// share one design (or that a redesigning study's do not).

#include <smc/core/design.h>
#include <smc/core/gain_schedule.h>
#include <smc/study/problem.h>
#include <string>
#include <vector>

#include <smc/compose/simulate_config.h>

namespace smc::compose {

/// A fingerprint of the gains the job flies: 16 hex digits of a hash of every entry of every
/// gain (the surface, the linear part, the law's matrices and scalars, the feedforward, the
/// offsets, each scheduled design) and of the smoothing. Equal designs give equal prints, bit
/// for bit; a study row carries it to show which design it flew.
std::string design_fingerprint(const SimulationJob& job);
/// The same for designed gains given as a problem, its design and its schedule.
std::string design_fingerprint(const study::Problem& problem, const Design& design,
                               const std::vector<ScheduledDesign>& schedule);
}  // namespace smc::compose
