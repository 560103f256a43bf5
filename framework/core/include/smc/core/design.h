#pragma once
/// @file design.h
/// The design chain: regular form → surface → the reaching law's linear part and its own
/// design-time terms → feedforward. The chain does not know which law it serves.

#include <smc/core/controller.h>
#include <smc/core/feedforward.h>
#include <smc/core/integral_action.h>
#include <smc/core/law_design.h>
#include <smc/core/linear_model.h>
#include <smc/core/plant.h>
#include <smc/core/reaching_law.h>
#include <smc/core/surface_designer.h>
#include <smc/core/uncertainty.h>
#include <smc/linalg/regular_form.h>
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace smc {

/// What to design besides the surface and the law.
struct DesignOptions {
  std::vector<std::string> tracked_outputs;      ///< State names for F_F; empty for none.
  std::optional<UncertaintyBounds> uncertainty;  ///< Handed to the law (ρ from Eq. 22).
  /// The point the model is linearized about (the plant's operating point, or its trim); the
  /// design is on the deviations x̃ = x − x_op, ũ = u − u_op. Empty vectors: the origin.
  OperatingPoint operating_point;
  /// Integral action on the tracked outputs (integral_action.h): the surface is designed on
  /// the plant augmented with the integrals of their errors. Needs tracked outputs.
  bool integral = false;
  /// The plant's input limits, which the integral action's anti-windup respects.
  InputLimits input_limits;
  /// > 0: the surface is designed on the ZOH model at this period
  /// (SurfaceDesigner::design_discrete(), `[surface] domain = "discrete"`); 0: continuous.
  double surface_period = 0.0;
};

/// Everything the chain computes.
struct Design {
  LinearModel model;
  linalg::RegularForm regular_form;
  Surface surface;
  std::string reaching_law;            ///< The law's name.
  Eigen::MatrixXd Phi;                 ///< m×m linear part of ṡ = Φ s + ψ(s).
  Eigen::MatrixXd L;                   ///< m×n linear part of u: G (A + B L) = Φ G.
  LawDesign law;                       ///< The law's own terms (P1, M, N, ρ for the unit vector).
  Eigen::MatrixXd G_unit;              ///< (G B)⁻¹ G: sign-free invariant of the surface.
  Eigen::VectorXcd closed_loop_poles;  ///< eig(A + B L), sorted by real part.
  double identity_residual = 0.0;      ///< reaching_identity_residual of L.
  std::optional<Feedforward> feedforward;
  OperatingPoint operating_point;  ///< x_op (n), u_op (m): what the gains act about.
  /// With integral action: its outputs and the plant's model. `model`, the surface, L, the
  /// poles, x_op and the feedforward's x_ss and H are then of the augmented model [x_r; x]
  /// (x_r first, zero at the operating point), and F = Ω22 − L_x Ω12 with L_x the columns of
  /// L on x: the integrals rest at zero on the nominal plant.
  std::optional<IntegralAction> integral;
  /// The plant's input limits (DesignOptions::input_limits), which a sampled law respects.
  InputLimits input_limits;
};

/// Runs the chain on a validated model for the law `law` (whose size must be m).
/// @throws DesignError whose stage() is the step that failed: kSurface (the designer), kLaw
///         (the law's design, or a law whose Φ is not a finite m×m matrix), kUncertainty (ΔB
///         too large) or kFeedforward (the tracked outputs cannot be held).
///         With options.integral, kFeedforward when the integrals cannot be driven
///         (integral_action_refusal()) or there are no tracked outputs.
/// @throws ParameterError from a component refusing a value, CareError from an LQR surface,
///         InvalidArgument for a malformed model, or an operating point of the wrong sizes or
///         non-finite.
Design design_controller(const LinearModel& model, const SurfaceDesigner& designer,
                         const ReachingLaw& law, const DesignOptions& options);

/// The gains that fly `design`: L, G, W = (G B)⁻¹, the feedforward's F and X_ss (none without
/// tracked outputs), and the offsets x_op, u_op and r_op = H x_op, the command that holds the
/// operating point. Zero offsets are left empty. (A singular G B gives a non-finite W, which
/// make_sliding_mode_controller() refuses.)
SlidingModeGains sliding_mode_gains(const Design& design);

}  // namespace smc
