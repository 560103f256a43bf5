#pragma once
/// @file expm.h
/// The matrix exponential by scaling and squaring with Padé approximants (Higham 2005).

#include <Eigen/Core>

namespace smc::linalg {

/// e^A for a square, finite A: the [m/m] Padé approximant (m ∈ {3, 5, 7, 9, 13}) chosen from
/// ‖A‖₁ with Higham's (2005) bounds θ_m, and for ‖A‖₁ > θ₁₃ scaling by 2⁻ˢ and s squarings,
/// s = ⌈log₂(‖A‖₁/θ₁₃)⌉. The Padé system is solved by LU with partial pivoting. A is first
/// balanced (balance.h, an exact similarity by powers of 2) when that lowers ‖A‖₁, and ‖A‖₁
/// means that of the balanced matrix then. In exact arithmetic the approximant's backward error
/// is ≤ 2⁻⁵³ (relative to A); each squaring doubles the relative error, so the error grows like
/// 2ˢ u ≈ ‖A‖₁ u / θ₁₃ (for a normal A this is the exponential's own condition number ‖A‖).
/// An empty A gives an empty e^A.
/// @throws InvalidArgument for a non-square or non-finite A, an ‖A‖₁ that would need more than
///         1000 squarings, or an e^A with entries beyond the range of double.
Eigen::MatrixXd expm(const Eigen::MatrixXd& A);

}  // namespace smc::linalg
