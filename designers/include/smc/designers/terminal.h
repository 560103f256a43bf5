#pragma once
/// @file terminal.h
/// The terminal and nonsingular terminal surface designers (Feng, Yu & Man 2002) for plants
/// whose m channels are second order: m position states of relative degree two.

#include <smc/core/component.h>
#include <smc/core/linear_model.h>
#include <smc/core/surface_designer.h>
#include <smc/core/terminal_surface.h>
#include <memory>
#include <string>

namespace smc {

/// Designs a terminal surface (terminal_surface.h) and, for the design chain's linear terms,
/// its linear-equivalent surface v + β e = 0 (p = q), normalized as G = [K I] T. Its sliding
/// poles are −β_i and the zero dynamics of the positions (n − 2m of them), which must be
/// stable. Diagnostics: "zero_dynamics" (their count).
class TerminalDesigner final : public SurfaceDesigner {
 public:
  /// @param surface the kind, positions (H, names), β, p and q, as the component checked them.
  explicit TerminalDesigner(TerminalSurface surface) : surface_(std::move(surface)) {}

  /// "terminal" or "nonsingular_terminal".
  std::string name() const override;

  /// @throws ParameterError (positions) when the positions do not have relative degree two in
  ///         the model of `rf` (H B ≠ 0 or H A B singular).
  /// @throws DesignError (kSurface) when the zero dynamics are not stable.
  Surface design(const linalg::RegularForm& rf) const override;

  const TerminalSurface& surface() const { return surface_; }

 private:
  TerminalSurface surface_;
};

/// Builds a TerminalDesigner of `kind` from the component parameters beta, p, q and positions
/// for `model` (the shared factory of both components).
/// @throws ParameterError naming the parameter: beta not positive (or not m entries), p or q
///         not positive integers, the exponent out of its range (1/2 < q/p < 1 terminal,
///         1 < p/q < 2 nonsingular), or positions that are not m distinct state names (the
///         default: the states B does not act on, which must be m).
std::unique_ptr<SurfaceDesigner> make_terminal_designer(TerminalKind kind, const ParameterSet& p,
                                                        const LinearModel& model);

/// Whether `designer` names one of the two terminal designers.
bool is_terminal_designer(const std::string& designer);

/// The parameter specs both components declare.
std::vector<ParameterSpec> terminal_parameter_specs();

}  // namespace smc
