#pragma once
/// @file terminal_controller.h
/// The sampled controller of a terminal surface (terminal_surface.h).

#include <smc/core/controller.h>
#include <smc/core/linear_model.h>
#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <smc/core/terminal_surface.h>
#include <Eigen/Core>
#include <memory>

namespace smc {

/// The controller of a terminal surface on the nominal `model` (A, B about the gains'
/// operating point). With ξ = x̃ − X_ss r̃, D = H A B, the surface s_T of terminal_surface.h
/// and its sliding variable in the scale of the linear-equivalent G, σ = Y⁻¹ s_T with
/// Y⁻¹ = G B D⁻¹:
///   u = u_op + U_ss r̃ + D⁻¹ (−H A² ξ − κ) + W (Φ σ + ψ(σ)),   W = (G B)⁻¹,
/// U_ss = F + L X_ss the steady input per unit command, κ = β (q/p) |e|^(q/p−1) v (terminal) or
/// (β q/p) sig(v)^(2−p/q) (nonsingular), the latter at most |v| / Ts in magnitude: within a
/// control period it may bring v to zero but not past it (its slope is infinite at v = 0, and
/// the held sample would otherwise chatter in a limit cycle of |v| ≈ (β q/p Ts / 2)^(q/(p−q))). On
/// the nominal plant this gives σ̇ = Φ σ + ψ(σ) (terminal) and ṡ_T = (p/q) |v|^(p/q−1) Y (Φ σ +
/// ψ(σ)) (nonsingular); at p = q the terminal kind is the linear controller u = L x̃ + F r̃ + W ψ(G
/// ξ) with L = W (Φ G − G A). The terminal surface's |e|^(q/p−1) is evaluated with |e| ≥ 1e-12 so
/// that it stays finite. The nonlinear term always acts on ξ (NonlinearOn does not apply). s
/// reports σ. Allocation-free per sample.
/// @throws InvalidArgument for inconsistent sizes, non-finite gains, a model that is not the
///         gains' (W G B ≠ I to 1e-8), H B ≠ 0 or a singular H A B, exponents out of range (the
///         terminal kind takes 1/2 < q/p ≤ 1, the nonsingular 1 ≤ p/q < 2), or a law whose size is
///         not m.
std::unique_ptr<Controller> make_terminal_controller(SlidingModeGains gains,
                                                     const LinearModel& model,
                                                     const TerminalSurface& surface,
                                                     const Eigen::MatrixXd& Phi,
                                                     std::unique_ptr<ReachingLaw> law,
                                                     std::unique_ptr<Smoothing> smoothing);

}  // namespace smc
