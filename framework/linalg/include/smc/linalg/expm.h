#pragma once
/// @file expm.h
/// The matrix exponential by scaling and squaring with Padé approximants (Higham 2005).

#include <Eigen/Core>

namespace smc::linalg {

/// e^A for a square, finite A: the [m/m] Padé approximant (m ∈ {3, 5, 7, 9, 13}) chosen from
/// ‖A‖₁ with Higham's (2005) bounds θ_m, and for ‖A‖₁ > θ₁₃ scaling by 2⁻ˢ and s squarings,
/// s = ⌈log₂(‖A‖₁/θ₁₃)⌉. The Padé system is solved by LU with partial pivoting. In exact
/// arithmetic the approximant's backward error is ≤ 2⁻⁵³ (relative to A); the squarings add
/// rounding errors of about ‖A‖ u for a normal A (the exponential's own condition number).
/// An empty A gives an empty e^A.
/// @throws InvalidArgument for a non-square or non-finite A, an ‖A‖₁ that would need more than
///         1000 squarings, or an e^A with entries beyond the range of double.
Eigen::MatrixXd expm(const Eigen::MatrixXd& A);

}  // namespace smc::linalg
