#pragma once
/// @file real_schur.h
/// Real Schur decomposition and eigenvalues of small dense real matrices.

#include <Eigen/Core>

namespace smc::linalg {

/// M = Q T Qᵀ with Q orthogonal and T upper quasi-triangular in standard form: 1×1 blocks for
/// real eigenvalues, 2×2 blocks [a b; c a] with b·c < 0 for complex pairs a ± √(−bc) i. Every
/// entry below the block diagonal is exactly zero, so T(k+1, k) ≠ 0 marks a 2×2 block at k.
struct RealSchurForm {
  Eigen::MatrixXd Q;
  Eigen::MatrixXd T;
};

/// Real Schur form by Householder reduction to Hessenberg form and the Francis double-shift QR
/// iteration with the deflation criterion of Ahues and Tisseur (as LAPACK's xLAHQR), written
/// for the small matrices of controller design (n up to a few dozen; O(n³) flops, no blocking).
/// Backward stable: ‖Q T Qᵀ − M‖ and ‖QᵀQ − I‖ are a small multiple of n ε ‖M‖ and n ε.
/// @throws InvalidArgument for a non-square or non-finite M, or when the QR iteration does not
///         converge in 30·max(10, n) iterations per eigenvalue.
RealSchurForm real_schur(const Eigen::MatrixXd& M);

/// Eigenvalues of M in no particular order, complex pairs adjacent with the positive imaginary
/// part first. M is balanced first (balance.h; as LAPACK's xGEEV and MATLAB's eig do), then the
/// same iteration as real_schur() runs restricted to the unreduced window, without Q.
/// A non-finite M gives a vector of NaN rather than an exception.
/// @throws InvalidArgument for a non-square M, or when the QR iteration does not converge.
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& M);

/// Eigenvalues of the diagonal blocks of a standardized quasi-triangular T (real_schur()'s T),
/// top to bottom, complex pairs with the positive imaginary part first.
/// @throws InvalidArgument for a non-square T.
Eigen::VectorXcd schur_eigenvalues(const Eigen::MatrixXd& T);

}  // namespace smc::linalg
