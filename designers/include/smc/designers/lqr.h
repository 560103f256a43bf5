#pragma once
/// @file lqr.h
/// The paper's LQR sliding surface (Eqs. 10'-14).

#include <smc/core/surface_designer.h>
#include <Eigen/Core>

namespace smc {

/// Minimizes ∫ xᵀ Q x dt on the sliding surface. With T Q Tᵀ = [Q11 Q12; Q21 Q22]:
/// Q* = Q11 − Q12 Q22⁻¹ Q21, A* = A11 − A12 Q22⁻¹ Q21, P solves the CARE of
/// (A*, A12, Q*, Q22), and K = Q22⁻¹ (Q21 + A12ᵀ P).
/// Diagnostics: "riccati_residual" (normalized), "newton_steps", "q_min_eigenvalue".
class LqrDesigner final : public SurfaceDesigner {
 public:
  /// @param Q n×n symmetric positive definite weight in the plant's own coordinates.
  /// @throws InvalidArgument if Q is not square, finite, symmetric (relative 1e-12) and
  ///         positive definite (naming its smallest eigenvalue).
  explicit LqrDesigner(Eigen::MatrixXd Q);

  std::string name() const override { return "lqr"; }

  /// @throws InvalidArgument if Q's size is not the plant's n.
  /// @throws CareError when the reduced Riccati equation has no stabilizing solution.
  Surface design(const linalg::RegularForm& rf) const override;

  /// Minimizes Σ x[k]ᵀ Q x[k] over the sampled sliding motion (Q per sample, as MATLAB's
  /// dlqr): the DARE of (Φ11, Φ12, Q11, Q22) with cross term Q12, K = (Q22 + Φ12ᵀ X Φ12)⁻¹
  /// (Φ12ᵀ X Φ11 + Q21). Diagnostics as design()'s ("riccati_residual" of the DARE,
  /// "dare_iterations").
  /// @throws CareError when the reduced DARE has no stabilizing solution.
  Surface design_discrete(const linalg::RegularForm& rf, double T) const override;

  const Eigen::MatrixXd& Q() const { return Q_; }

 private:
  // T Q Tᵀ in rf's coordinates, scaled to max |Q_ij| = 1, checked against rf's n.
  Eigen::MatrixXd regular_weight(const linalg::RegularForm& rf, double* scale) const;

  Eigen::MatrixXd Q_;
  double q_min_eigenvalue_ = 0.0;
};

}  // namespace smc
