#pragma once
/// @file gain_schedule.h
/// Gain scheduling: designs at several trim conditions, made comparable, and the checks that
/// say where interpolating between them is suspect.

#include <smc/core/design.h>
#include <smc/core/operating_model.h>
#include <Eigen/Core>
#include <string>
#include <vector>

namespace smc {

/// One design point of a schedule: its value of the scheduling variable σ, the operating
/// model there and the design about it.
struct ScheduledDesign {
  double sigma = 0.0;
  OperatingModel point;
  Design design;
};

/// Makes the signs of the surface's rows canonical: row i of G is flipped when (G B)_ii < 0,
/// so that designs at neighbouring conditions (whose Householder reflections may pick opposite
/// signs) can be interpolated. A flip changes nothing the controller does when the law's Φ is
/// diagonal (L is unchanged, and W ψ(s) is odd in each channel), so rows are flipped only then;
/// the law's matrices of sliding rows and state columns (M = P1 G) are flipped with G.
/// @return the rows that could not be made canonical: (G B)_ii = 0, or Φ not diagonal.
std::vector<Eigen::Index> normalize_surface_signs(Design& design);

/// One sentence per pair of neighbouring design points (sorted by σ) between which linear
/// interpolation is suspect:
/// - sliding poles that cross: a real pair turns complex or back, or the poles, matched to
///   their nearest neighbours, change their order by real part;
/// - a row of G whose sign flips (the rows' inner product is negative);
/// - the gains halfway between the two do not stabilize the linear model at either point
///   (eig(A + B L) with L interpolated leaves the open left half-plane).
/// `variable` names σ in the sentences.
std::vector<std::string> schedule_warnings(const std::vector<ScheduledDesign>& points,
                                           const std::string& variable);

}  // namespace smc
