#pragma once
/// @file care.h
/// Continuous algebraic Riccati equation Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0.

#include <Eigen/Core>

namespace smc::linalg {

/// How care() finds X.
enum class CareMethod {
  kAuto,   ///< SDA for n ≤ 12 when its condition estimate allows, else Schur (the default).
  kSda,    ///< Structure-preserving doubling whenever it converges (Schur only if it fails).
  kSchur,  ///< Laub's Schur method.
};

/// "auto", "sda" or "schur".
const char* care_method_name(CareMethod method);

/// Options of care().
struct CareOptions {
  int max_newton_steps = 4;               ///< Newton-Kleinman refinements after the solve.
  double residual_tolerance = 1e-13;      ///< Stop refining below this normalized residual.
  CareMethod method = CareMethod::kAuto;  ///< Which method; see care().
  /// kAuto keeps the SDA result only when its condition estimate (CareSolution::condition) is
  /// at most this and its residual before refinement at most `sda_max_residual`.
  double sda_max_condition = 1e5;
  double sda_max_residual = 1e-11;  ///< See sda_max_condition.
};

/// Solution of the CARE.
struct CareSolution {
  Eigen::MatrixXd X;                       ///< Stabilizing solution, symmetric.
  Eigen::MatrixXd K;                       ///< R⁻¹ Bᵀ X, the LQR gain (u = −K x).
  Eigen::VectorXcd closed_loop_poles;      ///< eig(A − B K), sorted by real part.
  double residual = 0.0;                   ///< care_residual() of X.
  int newton_steps = 0;                    ///< Refinements applied.
  CareMethod method = CareMethod::kSchur;  ///< The method that produced X: kSda or kSchur.
  /// The measured condition estimate of that method: for kSda the largest 1/rcond of the
  /// matrices it inverted (A − γI, W_γ and every I + G_k H_k), for kSchur 1/rcond of U11.
  double condition = 0.0;
};

/// The stabilizing solution X, then Newton-Kleinman refinement while the normalized residual is
/// above CareOptions::residual_tolerance. Two methods (docs/care-methods.md):
/// - SDA, the structure-preserving doubling algorithm on the Cayley transform of the
///   Hamiltonian H = [A −G; −Q −Aᵀ], G = B R⁻¹ Bᵀ, in fixed-size storage for n ≤ 12;
/// - Laub's Schur method on H, balanced first (see balance.h), with a real Schur form ordered
///   by block swaps in real arithmetic (stable eigenvalues first; see schur_reorder.h),
///   X = U21 U11⁻¹.
/// With CareMethod::kAuto the SDA result is kept when it converged, its condition estimate is
/// ≤ sda_max_condition, its residual ≤ sda_max_residual and it stabilizes A − B K; otherwise
/// (and for n > 12) the Schur method solves the problem, and also diagnoses every failure, so
/// the errors below do not depend on the method.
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
