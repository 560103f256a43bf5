#pragma once
/// @file smoothing.h
/// Smoothing of the discontinuous primitives of a sliding-mode law: the unit vector v / ‖v‖
/// and the componentwise sign. A reaching law calls these through the interface only.

#include <smc/core/code_model.h>
#include <smc/core/component.h>
#include <memory>
#include <string>
#include <vector>

namespace smc {

/// One smoothing scheme. Implementations are immutable and cheap to call (no allocation).
class Smoothing {
 public:
  virtual ~Smoothing() = default;

  /// Registry name ("none", "unit_vector_delta", "saturation", "tanh").
  virtual std::string name() const = 0;

  /// The width parameter (δ, φ or ε); 0 for "none".
  virtual double width() const = 0;

  /// The scalar g(‖v‖) with smoothed unit vector = g(‖v‖) v. For "none" g = 1/‖v‖. Every
  /// scheme returns 0 at ‖v‖ = 0, where g v = 0 whatever g is (so no 0·(1/δ) overflow).
  /// @param norm ‖v‖ ≥ 0.
  virtual double unit_gain(double norm) const = 0;

  /// Smoothed sgn(v) of one component.
  virtual double sign(double v) const = 0;
};

/// The smoothing as `smc codegen` sees it: its name as the kind and "width".
CodeModel code_model(const Smoothing& smoothing);

/// A smoothing scheme as a component (one file in framework/src/smoothings/).
using SmoothingComponent = Component<std::unique_ptr<Smoothing>>;

/// Every smoothing scheme, sorted by name.
const std::vector<SmoothingComponent>& smoothings();

/// The smoothing of a design that names none ([smoothing] kind, study::Problem, Python).
inline constexpr const char* kDefaultSmoothing = "unit_vector_delta";

/// Exact primitives: v / ‖v‖ (0 at v = 0) and sgn v (0 at 0).
std::unique_ptr<Smoothing> make_no_smoothing();

/// The paper's Eq. 23: v / (‖v‖ + δ), and v / (|v| + δ) per component.
/// @throws ParameterError ("delta") unless δ ≥ 0 and finite.
std::unique_ptr<Smoothing> make_unit_vector_delta(double delta);

/// Boundary layer of width φ: v / max(‖v‖, φ), and sat(v / φ) per component.
/// @throws ParameterError ("delta") unless φ > 0 and finite.
std::unique_ptr<Smoothing> make_saturation(double phi);

/// Hyperbolic tangent of width ε: tanh(‖v‖ / ε) v / ‖v‖, and tanh(v / ε) per component.
/// @throws ParameterError ("delta") unless ε > 0 and finite.
std::unique_ptr<Smoothing> make_tanh(double epsilon);

}  // namespace smc
