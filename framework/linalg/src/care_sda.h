#pragma once
// The structure-preserving doubling algorithm (SDA) for the CARE, the fast method of care()
// for small n. Internal to linalg (care.cc); the public API is care.h.

#include <Eigen/Core>

namespace smc::linalg::detail {

/// Largest n the SDA runs for: its n×n matrices have a fixed maximum size (no heap).
inline constexpr Eigen::Index kSdaMaxOrder = 12;

/// Result of care_sda().
struct SdaResult {
  Eigen::MatrixXd X;       ///< The limit of H_k (valid only when converged).
  double condition = 0.0;  ///< max 1/rcond over every matrix inverted (A − γI, W_γ, I + G_k H_k).
  double gamma = 0.0;      ///< The Cayley parameter used.
  int iterations = 0;      ///< Doubling steps taken.
  bool converged = false;  ///< H_k settled to rounding level with finite entries.
};

/// SDA (Chu, Fan, Lin; Huang, Li, Lin) for Aᵀ X + X A − X G X + Q = 0 with G, Q symmetric:
/// the Cayley transform (H − γI)⁻¹(H + γI) of the Hamiltonian in standard symplectic form
/// (E_0, G_0, H_0), then E ← E W⁻¹ E, G ← G + E W⁻¹ G Eᵀ, H ← H + Eᵀ H W⁻¹ E with
/// W = I + G H, until H stops changing; H_k → X quadratically when the stabilizing solution
/// exists. The problem is first scaled by an exact diagonal symplectic scaling; γ > 0 is
/// |det H|^(1/2n), the geometric mean of the Hamiltonian's |λ| (a norm bound when H is
/// singular), doubled while A − γI is nearly singular.
/// Every inverse is explicit (Gauss-Jordan, partial pivoting) so its exact rcond is known.
/// n = A.rows() ≤ kSdaMaxOrder. @throws nothing: failure is `converged == false`.
SdaResult care_sda(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                   int max_iterations = 50);

}  // namespace smc::linalg::detail
