#pragma once
/// @file dare.h
/// Discrete algebraic Riccati equation
/// X = Aᵀ X A − (Aᵀ X B + N) (R + Bᵀ X B)⁻¹ (Bᵀ X A + Nᵀ) + Q.

#include <Eigen/Core>

namespace smc::linalg {

/// Solution of the DARE.
struct DareSolution {
  Eigen::MatrixXd X;                   ///< Stabilizing solution, symmetric.
  Eigen::MatrixXd K;                   ///< (R + Bᵀ X B)⁻¹ (Bᵀ X A + Nᵀ): u[k] = −K x[k].
  Eigen::VectorXcd closed_loop_poles;  ///< eig(A − B K), sorted by modulus.
  double residual = 0.0;               ///< dare_residual() of X.
  int iterations = 0;                  ///< Doubling steps plus Newton steps.
};

/// The stabilizing solution (every closed-loop pole strictly inside the unit circle) of the
/// DARE with cross term N (n×m; an empty N is zero), as MATLAB's and Octave's `dare` and SciPy's
/// `solve_discrete_are(A, B, Q, R, s=N)`. Q − N R⁻¹ Nᵀ must be symmetric positive semidefinite,
/// R symmetric positive definite. A may be singular: no step inverts it.
///
/// Method: the cross term is removed (A − B R⁻¹ Nᵀ, Q − N R⁻¹ Nᵀ), the structure-preserving
/// doubling algorithm (Chu, Fan and Lin 2005; at most 100 steps, quadratically convergent)
/// solves the result, and Newton-Hewer steps (each a Stein equation solved on a complex Schur
/// form; one or two as a rule) refine X while they lower a residual above 1e-13. When that
/// gives no stabilizing X (an unstable mode that Q does not see, e.g. Q = 0, can stop doubling
/// at a non-stabilizing solution), Hewer's iteration (at most 40 steps) starts from the solution
/// for Q − N R⁻¹ Nᵀ + δ I instead, δ = max(‖Q − N R⁻¹ Nᵀ‖_F, ‖R‖_F / ‖B‖_F²).
/// @throws InvalidArgument for sizes, non-finite entries, asymmetric Q or R, R not definite.
/// @throws CareError kUnstabilizable when (A, B) has a mode on or outside the unit circle that
///         B cannot reach, kImaginaryAxis when the symplectic pencil has eigenvalues on the
///         unit circle (a mode on it that Q − N R⁻¹ Nᵀ does not see), kNotConverged when
///         no stabilizing X with residual ≤ 1e-10 is found.
DareSolution dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                  const Eigen::MatrixXd& R, const Eigen::MatrixXd& N = Eigen::MatrixXd());

/// ‖AᵀXA − X − (AᵀXB + N)(R + BᵀXB)⁻¹(BᵀXA + Nᵀ) + Q‖_F, relative to
/// ‖Q‖_F + ‖X‖_F + ‖A‖_F² ‖X‖_F + the norm of the subtracted term.
/// @throws InvalidArgument as dare() does for sizes and entries, and for X not n×n.
double dare_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& X,
                     const Eigen::MatrixXd& N = Eigen::MatrixXd());

}  // namespace smc::linalg
