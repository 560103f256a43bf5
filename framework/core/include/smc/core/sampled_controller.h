#pragma once
/// @file sampled_controller.h
/// Sliding modes designed on the sampled model. An emulated law (the default) is the
/// continuous-time design evaluated at each sample and held. A sampled law places the sliding
/// variable of the next sample on the nominal ZOH model x[k+1] = Φ x[k] + Γ u[k] (c2d.h):
/// u[k] = (G Γ)⁻¹ (s[k+1] − G Φ e[k]) + the equilibrium input, with s[k+1] from the reaching
/// law's explicit step (Gao, Wang & Homaifa 1995) or implicit step (Acary & Brogliato 2010).

#include <smc/core/controller.h>
#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <smc/linalg/c2d.h>
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

namespace smc {

/// How a reaching law is flown on a sampled loop.
enum class Discretization {
  kEmulated,  ///< The continuous-time law, evaluated at each sample and held (ZOH).
  kExplicit,  ///< On the sampled model, s[k+1] = s + T (Φ s + ψ(s)) (Gao's law).
  kImplicit,  ///< On the sampled model, s[k+1] ∈ s + T (Φ s[k+1] + ψ(s[k+1])), set-valued.
};

/// "emulated", "explicit" or "implicit".
const char* to_string(Discretization d);

/// The Discretization whose to_string() is `name`, or nullopt.
std::optional<Discretization> discretization_named(const std::string& name);

/// What each discretization means, for messages that refuse another word.
inline constexpr const char* kDiscretizationChoices =
    "\"emulated\" (the continuous law, sampled and held), \"explicit\" (on the sampled "
    "model: Gao's discrete reaching law) or \"implicit\" (on the sampled model, backward Euler: "
    "no numerical chattering)";

/// What a sampled controller knows besides its gains.
struct SampledLawOptions {
  /// The loop's computation delay in samples (SimulationOptions::control_delay): the input
  /// computed at k acts from k + delay, so the controller predicts e[k + delay] on the nominal
  /// model from the inputs still in flight and places s[k + delay + 1].
  int delay = 0;
  /// Estimate the input-equivalent disturbance from the last sample's prediction error,
  /// ŵ = (G Γ)⁻¹ (s[k] − G (Φ e[k−1] + Γ u[k−1])), and cancel it (Acary, Brogliato & Orlov
  /// 2012): a constant matched disturbance then leaves s[k] = 0 exactly. Used only while
  /// sliding, when the corrected prediction of s is within delay + 1 steps of s = 0 in every
  /// channel (ReachingLaw::step_reaches_zero() of s / (delay + 1)), and after a sample within
  /// the input limits:
  /// in the reaching phase, or against a saturated actuator, the error is not the
  /// disturbance alone, and cancelling it would wind up.
  bool predict_disturbance = true;
  /// The input limits (size m each, or empty for none): the correction beyond the equilibrium
  /// input is scaled into them, keeping its direction (Utkin), and the prediction uses what
  /// the plant then receives.
  Eigen::VectorXd u_min, u_max;
};

/// Composes the gains of a design (G, F, X_ss, the offsets; L and W are not used), the
/// nominal sampled model of its linear model at the control period, a reaching law and a
/// smoothing (the explicit step's sign) into a controller acting on e = x̃ − X_ss r̃.
/// @throws InvalidArgument for sizes that disagree, non-finite gains, kEmulated, an implicit
///         discretization of a law without one, a delay outside [0, kMaxControlDelay].
/// @throws DesignError when G Γ is singular (or its condition number is above 1e12): the
///         surface cannot be placed in one sample.
/// @throws ParameterError ("reaching", "discretization") when the explicit step of the law's
///         linear part, I + T Φ, has an eigenvalue on or outside the unit circle.
std::unique_ptr<Controller> make_sampled_controller(SlidingModeGains gains,
                                                    const linalg::SampledModel& model,
                                                    std::unique_ptr<ReachingLaw> law,
                                                    std::unique_ptr<Smoothing> smoothing,
                                                    Discretization discretization,
                                                    const SampledLawOptions& options);

}  // namespace smc
