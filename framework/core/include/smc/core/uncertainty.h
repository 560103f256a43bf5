#pragma once
/// @file uncertainty.h
/// Matching conditions and the switching gain ρ from uncertainty bounds (the paper's Eq. 22).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace smc {

/// Split of a perturbation Δ (n×k) into its matched part B X and the rest.
struct MatchedSplit {
  Eigen::MatrixXd X;            ///< B⁺ Δ (the paper's D, E or F).
  double norm = 0.0;            ///< ‖X‖₂.
  double unmatched_norm = 0.0;  ///< ‖(I − B B⁺) Δ‖₂; zero when Δ is in the range of B.
  double relative_unmatched = 0.0;  ///< unmatched_norm / ‖Δ‖₂ (0 for Δ = 0).
  bool matched = true;              ///< relative_unmatched ≤ 1e-9.
};

/// Splits Δ against the range of B. @throws InvalidArgument for sizes or non-finite entries.
MatchedSplit match(const Eigen::MatrixXd& B, const Eigen::MatrixXd& Delta);

/// Declared worst-case uncertainty of ẋ = (A + ΔA) x + (B + ΔB) u + C v, y = x + w.
struct UncertaintyBounds {
  std::optional<Eigen::MatrixXd> delta_A;  ///< n×n, or absent for none.
  std::optional<Eigen::MatrixXd> delta_B;  ///< n×m.
  std::optional<Eigen::MatrixXd> C;        ///< n×l disturbance input.
  double v_max = 0.0;                      ///< max ‖v‖.
  double w_max = 0.0;                      ///< ρ_w = max ‖w‖, measurement error.
};

/// ρ(y) = α + β ‖y‖ that dominates the matched uncertainty.
struct RhoBound {
  MatchedSplit D, E, F;
  double alpha = 0.0;  ///< Eq. 22 as printed.
  double beta = 0.0;
  double alpha_tight = 0.0;  ///< Re-derived from Eq. 21 (see docs/concepts.md): never larger.
  double beta_tight = 0.0;
  bool matched = true;  ///< Every declared perturbation lies in the range of B.
  std::vector<std::string> notes;
};

/// Computes ρ for the linear gain L. With D = B⁺ΔA, E = B⁺ΔB, F = B⁺C:
/// Eq. 22 as printed: α = [(2‖D‖ + ‖L‖ + ‖EL‖) ρ_w + ‖F‖ v_max] / (1 − ‖E‖),
/// β = (‖D‖ + ‖L‖) / (1 − ‖E‖); re-derived: α = [(‖D‖ + ‖L‖) ρ_w + ‖F‖ v_max] / (1 − ‖E‖),
/// β = (‖D‖ + ‖EL‖) / (1 − ‖E‖). Unmatched parts are reported in `notes` and `matched`; the
/// bound then covers only the matched part and does not guarantee sliding.
/// @throws ParameterError ("uncertainty", "delta_A"/"delta_B"/"v_max"/"w_max") for a matrix of
///         the wrong size or a bound that is negative or not finite.
/// @throws InvalidArgument for other sizes (L) and non-finite entries.
/// @throws DesignError (stage kUncertainty) when ‖E‖ ≥ 1 (the input uncertainty can cancel
///         the control).
RhoBound rho_from_bounds(const Eigen::MatrixXd& B, const Eigen::MatrixXd& L,
                         const UncertaintyBounds& bounds);

/// The largest ‖y‖ for which a gain `rho` covers the bound α + β ‖y‖: (ρ − α)/β; +inf when
/// β = 0 and ρ ≥ α; none when ρ < α (it covers no ‖y‖ at all).
std::optional<double> rho_covers_up_to(double rho, double alpha, double beta);

}  // namespace smc
