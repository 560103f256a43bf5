#pragma once
/// @file integral_sliding.h
/// Integral sliding mode (Utkin & Shi 1996): the sliding variable
/// σ = G (x̃ − x̃(0) − ∫ (A x̃ + B u_0) dt) is zero at the first sample, so there is no reaching
/// phase. From t = 0 the plant follows the nominal closed loop of the linear part
/// u_0 = L x̃ + F r̃, and the law's discontinuous part rejects what is matched.

#include <smc/core/controller.h>
#include <smc/core/linear_model.h>
#include <memory>

namespace smc {

/// The integral sliding-mode controller of `gains` on the nominal `model` (its A and B, about
/// the gains' operating point): u = u_op + u_0 + W ψ(σ), with u_0 = L x̃ + F r̃ and σ as above.
/// The integral runs over the samples: A x̃ by the trapezoidal rule, B u_0 exactly (u_0 is held
/// between samples). x̃(0) is the first sample after construction or reset(). The nonlinear
/// term always acts on σ (NonlinearOn does not apply). Allocation-free per sample.
/// @throws InvalidArgument for inconsistent sizes, non-finite gains, or a model that is not
///         the gains' (n states, m inputs).
std::unique_ptr<Controller> make_integral_sliding_controller(SlidingModeGains gains,
                                                             const LinearModel& model,
                                                             std::unique_ptr<ReachingLaw> law,
                                                             std::unique_ptr<Smoothing> smoothing);

}  // namespace smc
