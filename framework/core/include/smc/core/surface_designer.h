#pragma once
/// @file surface_designer.h
/// The abstract sliding-surface designer and the Surface it returns.

#include <smc/core/terminal_surface.h>
#include <smc/linalg/regular_form.h>
#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace smc {

/// A sliding surface s = G x with G = [K I] T (the paper's normalization, G B = B2).
struct Surface {
  std::string designer;            ///< Name of the designer that made it.
  Eigen::MatrixXd K;               ///< m×(n−m): q2 = −K q1 on the surface.
  Eigen::MatrixXd G;               ///< m×n.
  Eigen::VectorXcd sliding_poles;  ///< eig(A11 − A12 K), sorted by real part.
  /// Named figures of merit, e.g. {"riccati_residual", 3e-16}.
  std::vector<std::pair<std::string, double>> diagnostics;
  std::vector<std::string> notes;  ///< Human remarks (e.g. "A12 has rank 1 < m = 2").
  Eigen::MatrixXd riccati_P;       ///< Riccati solution of an LQR design; empty otherwise.
  /// A terminal designer's surface (terminal_surface.h): G is then its linear-equivalent
  /// surface, and the simulation flies the terminal one.
  std::optional<TerminalSurface> terminal;
  /// > 0 for a surface designed on the sampled model at this period (SurfaceDesigner::
  /// design_discrete()); G, K and sliding_poles are then re-expressed on the continuous
  /// regular form (sliding_poles: of the continuous sliding motion on that surface).
  double sample_period = 0.0;
  /// With sample_period: eig(Φ11 − Φ12 K_d), the sampled sliding motion's poles (|z| < 1).
  Eigen::VectorXcd discrete_poles;
};

/// Designs K for the reduced-order system q̇1 = A11 q1 + A12 q2 (q2 as the virtual input).
/// Implementations are immutable after construction and `design` is const and thread safe.
class SurfaceDesigner {
 public:
  virtual ~SurfaceDesigner();

  /// Registry name, e.g. "lqr".
  virtual std::string name() const = 0;

  /// Designs the surface for `rf`.
  /// @throws InvalidArgument when the designer's options do not fit the plant's sizes.
  /// @throws DesignError (or CareError) when the design cannot be done.
  virtual Surface design(const linalg::RegularForm& rf) const = 0;

  /// Designs the surface on the regular form of the sampled model x[k+1] = Φ x + Γ u at period
  /// T (`rf` holds Φ11, Φ12, ... in place of A11, A12, ...): K for the reduced discrete system
  /// q1[k+1] = Φ11 q1 + Φ12 q2, whose poles lie inside the unit circle.
  /// @throws ParameterError ("surface", "domain") for a designer with no discrete-time design
  ///         (the default); as design() otherwise.
  virtual Surface design_discrete(const linalg::RegularForm& rf, double T) const;
};

/// Builds the Surface record from K: G = [K I] T and the sliding poles eig(A11 − A12 K).
Surface make_surface(const std::string& designer, const linalg::RegularForm& rf,
                     const Eigen::MatrixXd& K);

/// As make_surface(designer, rf, K) for a designer that already has eig(A11 − A12 K), e.g. the
/// LQR design, whose Riccati closed loop A* − A12 Q22⁻¹ A12ᵀ P is A11 − A12 K: `sliding_poles`
/// (n − m of them, any order) are stored sorted by real part instead of being recomputed.
/// @throws InvalidArgument when `sliding_poles` does not have n − m entries.
Surface make_surface(const std::string& designer, const linalg::RegularForm& rf,
                     const Eigen::MatrixXd& K, const Eigen::VectorXcd& sliding_poles);

}  // namespace smc
