#pragma once
/// @file design.h
/// The paper's whole design chain: regular form → surface → unit-vector law → feedforward → ρ.

#include <smc/feedforward.h>
#include <smc/linalg/regular_form.h>
#include <smc/linear_model.h>
#include <smc/surface_designer.h>
#include <smc/uncertainty.h>
#include <smc/unit_vector_law.h>
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace smc {

/// What to design besides the surface.
struct DesignOptions {
  /// m×m linear part Φ of the reaching law ṡ = Φ s + ψ(s): Λ3* (Hurwitz) for the unit-vector
  /// law, anything (often 0) for the others.
  Eigen::MatrixXd lambda3_star;
  /// Synthesize the Ryan-Corless unit-vector law (P1, M, N). When false only the linear part
  /// L = (G B)⁻¹ (Φ G − G A) is computed and P1, M, N stay empty.
  bool unit_vector = true;
  std::vector<std::string> tracked_outputs;      ///< State names for F_F; empty for none.
  std::optional<UncertaintyBounds> uncertainty;  ///< For ρ from Eq. 22.
};

/// Everything the chain computes.
struct Design {
  LinearModel model;
  linalg::RegularForm regular_form;
  Surface surface;
  UnitVectorGains law;
  Eigen::MatrixXd G_unit;              ///< (G B)⁻¹ G: sign-free invariant of the surface.
  Eigen::VectorXcd closed_loop_poles;  ///< eig(A + B L), sorted by real part.
  double identity_residual = 0.0;      ///< reaching_identity_residual of L.
  std::optional<Feedforward> feedforward;
  std::optional<RhoBound> rho_bound;
};

/// Runs the chain on a validated model.
/// @throws InvalidArgument, DesignError or CareError from the steps, with their messages.
Design design_controller(const LinearModel& model, const SurfaceDesigner& designer,
                         const DesignOptions& options);

}  // namespace smc
