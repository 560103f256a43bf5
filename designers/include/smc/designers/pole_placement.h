#pragma once
/// @file pole_placement.h
/// Sliding surface by placing the n − m sliding poles, eig(A11 − A12 K).

#include <smc/core/surface_designer.h>
#include <Eigen/Core>

namespace smc {

/// Places the sliding poles with linalg::place on (A11, A12). When A12 has rank r < m (fewer
/// independent virtual inputs than sliding variables) it places with the r-dimensional range of
/// A12 from its SVD, A12 = U_r Σ_r V_rᵀ, and maps back K = V_r K_r, as the Edwards-Spurgeon
/// toolbox does; a note records r. Diagnostics: "max_pole_error", "eigenvector_condition",
/// "a12_rank".
class PolePlacementDesigner final : public SurfaceDesigner {
 public:
  /// @param poles the n − m requested sliding poles; complex ones in conjugate pairs.
  /// @throws InvalidArgument for non-finite poles, unpaired complex poles, or a pole in the
  ///         closed right half plane (a sliding mode must be stable).
  explicit PolePlacementDesigner(Eigen::VectorXcd poles);

  std::string name() const override { return "pole_placement"; }

  /// @throws InvalidArgument if the number of poles is not n − m, or a pole repeats more
  ///         often than rank A12.
  /// @throws DesignError if (A11, A12) is not controllable or placement fails.
  Surface design(const linalg::RegularForm& rf) const override;

  /// Places the sampled sliding poles z = e^{s T} of the requested s on (Φ11, Φ12), the exact
  /// discrete equivalents of the continuous poles. Throws as design().
  Surface design_discrete(const linalg::RegularForm& rf, double T) const override;

  const Eigen::VectorXcd& poles() const { return poles_; }

 private:
  Surface place_surface(const linalg::RegularForm& rf, const Eigen::VectorXcd& poles) const;

  Eigen::VectorXcd poles_;
};

}  // namespace smc
