#pragma once
/// @file schur_reorder.h
/// Reordering of real Schur forms in real arithmetic (as LAPACK's xTREXC / xTRSEN).

#include <Eigen/Core>
#include <complex>
#include <functional>
#include <optional>

namespace smc::linalg {

/// Swaps the adjacent diagonal blocks T11 (n1×n1 at row j) and T22 (n2×n2 at row j + n1) of the
/// standardized quasi-triangular T (real_schur()'s T), n1, n2 ∈ {1, 2}, by an orthogonal
/// similarity applied to all of T and to the columns j .. j+n1+n2−1 of Q, so M = Q T Qᵀ keeps
/// holding. Two 1×1 blocks are swapped by a rotation; otherwise T11 X − X T22 = T12 is solved
/// and [−X; I] gives the invariant subspace of T22. Moved 2×2 blocks are re-standardized, and
/// may split into two 1×1 blocks when their eigenvalues are (nearly) real.
/// @return false, with T and Q unchanged, when the swap would not be backward stable (the
///         eigenvalues of the blocks are too close): as xLAEXC, the swap is accepted when the
///         coupling block it leaves below the diagonal and the change of a moved 1×1 block are
///         at most 10 ε max|T_jj| (the largest entry of the p×p diagonal block).
/// @throws InvalidArgument for inconsistent sizes or a block that runs past the end of T.
bool swap_schur_blocks(Eigen::MatrixXd& T, Eigen::MatrixXd& Q, Eigen::Index j, int n1, int n2);

/// Reorders the real Schur form M = Q T Qᵀ so that every eigenvalue with `select(λ)` true comes
/// first, keeping the relative order of the other blocks as far as swaps allow. `select` must
/// give the same answer for λ and conj(λ) (a real form keeps conjugate pairs together).
/// @return the number of leading eigenvalues that satisfy `select`, or std::nullopt when a swap
///         was rejected as ill-conditioned (T, Q then hold a valid, partly reordered Schur form).
/// @throws InvalidArgument for a non-square T, Q without T's column count, or a `select` that
///         separates a conjugate pair.
std::optional<Eigen::Index> reorder_real_schur(
    Eigen::MatrixXd& T, Eigen::MatrixXd& Q,
    const std::function<bool(std::complex<double>)>& select);

}  // namespace smc::linalg
