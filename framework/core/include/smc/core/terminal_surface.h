#pragma once
/// @file terminal_surface.h
/// Terminal sliding surfaces for second-order channels (Feng, Yu & Man 2002). Each of the m
/// channels has a position e_i = H_i ξ of relative degree two (H B = 0, D = H A B invertible)
/// and its rate v_i = ė_i = H_i A ξ, on the deviation ξ = x̃ − X_ss r̃ from the commanded
/// steady state. With sig(z)^a = |z|^a sgn(z), channel i's surface is
///  - terminal:             s_i = v_i + β_i sig(e_i)^(q/p),   1/2 < q/p < 1;
///  - nonsingular terminal: s_i = β_i e_i + sig(v_i)^(p/q),   1 < p/q < 2 (Feng et al.'s
///    e + sig(v)^(p/q) / β, times β).
/// On s = 0 both reach e = 0 in finite time: ė = −β sig(e)^(q/p) and ė = −β^(q/p) sig(e)^(q/p).
/// With p = q both are the linear surface v + β e = 0, the one the design chain uses for its
/// linear terms (the linear-equivalent surface, normalized as G = Y⁻¹ (H A + diag(β) H)).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace smc {

/// Which terminal surface.
enum class TerminalKind {
  kTerminal,     ///< s = v + β sig(e)^(q/p): its control has |e|^(q/p − 1) v, singular at e = 0.
  kNonsingular,  ///< s = β e + sig(v)^(p/q): its control has sig(v)^(2 − p/q), bounded.
};

/// A terminal surface: what the designer chose, on the plant's states.
struct TerminalSurface {
  TerminalKind kind = TerminalKind::kNonsingular;
  std::vector<std::string> positions;  ///< The m position states' names, one per channel.
  Eigen::MatrixXd H;                   ///< m×n: e = H ξ (rows of the identity).
  Eigen::VectorXd beta;                ///< m, > 0.
  int p = 5;                           ///< Odd in the papers; only the ratio matters here.
  int q = 3;

  /// The exponent of the surface: q/p (terminal) or p/q (nonsingular).
  double exponent() const;
  /// The formula, for reports: "s = v + beta sig(e)^(3/5)".
  std::string formula() const;
};

}  // namespace smc
