#pragma once
/// @file expm.h
/// The matrix exponential by scaling and squaring with Padé approximants (Higham 2005).

#include <Eigen/Core>

namespace smc::linalg {

/// e^A for a square, finite A: the [m/m] Padé approximant (m ∈ {3, 5, 7, 9, 13}) chosen from
/// ‖A‖₁ with Higham's (2005) bounds θ_m, and for ‖A‖₁ > θ₁₃ scaling by 2⁻ˢ and s squarings.
/// Relative accuracy near unit roundoff in exact arithmetic of the approximant (backward error
/// ≤ 2⁻⁵³).
/// @throws InvalidArgument for a non-square or non-finite A, or ‖A‖₁ so large that e^A would
///         overflow (s > 1000).
Eigen::MatrixXd expm(const Eigen::MatrixXd& A);

}  // namespace smc::linalg
