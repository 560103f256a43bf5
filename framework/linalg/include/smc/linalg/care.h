#pragma once
/// @file care.h
/// Continuous algebraic Riccati equation Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0.

#include <Eigen/Core>

namespace smc::linalg {

/// Options of care().
struct CareOptions {
  int max_newton_steps = 4;           ///< Newton-Kleinman refinements after the Schur solve.
  double residual_tolerance = 1e-13;  ///< Stop refining below this normalized residual.
};

/// Solution of the CARE.
struct CareSolution {
  Eigen::MatrixXd X;                   ///< Stabilizing solution, symmetric.
  Eigen::MatrixXd K;                   ///< R⁻¹ Bᵀ X, the LQR gain (u = −K x).
  Eigen::VectorXcd closed_loop_poles;  ///< eig(A − B K), sorted by real part.
  double residual = 0.0;               ///< care_residual() of X.
  int newton_steps = 0;                ///< Refinements applied.
};

/// Laub's Schur method on the Hamiltonian H = [A −B R⁻¹ Bᵀ; −Q −Aᵀ], balanced first (see
/// balance.h), with a real Schur form ordered by block swaps in real arithmetic (stable
/// eigenvalues first; see schur_reorder.h), X = U21 U11⁻¹, then Newton-Kleinman refinement while
/// the residual is above CareOptions::residual_tolerance.
/// Q must be symmetric positive semidefinite, R symmetric positive definite.
/// @throws InvalidArgument for sizes, non-finite entries, asymmetric Q/R, or R not definite.
/// @throws CareError kUnstabilizable when (A, B) has an unstable mode B cannot reach,
///         kImaginaryAxis when H has eigenvalues on the imaginary axis (an undetectable mode on
///         the axis), kSingularU11 when the stable subspace is not a graph.
CareSolution care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                  const Eigen::MatrixXd& R, const CareOptions& options = {});

/// ‖AᵀX + XA − XGX + Q‖_F / (‖Q‖_F + 2‖A‖_F‖X‖_F + ‖G‖_F‖X‖_F²) with G = B R⁻¹ Bᵀ.
/// @throws InvalidArgument as care() does for the sizes, non-finite entries and asymmetric Q or
///         R, and for an X that is not n×n (R is not checked for definiteness).
double care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& X);

}  // namespace smc::linalg
