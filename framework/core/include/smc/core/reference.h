#pragma once
/// @file reference.h
/// Command signals r(t) for one tracked output.

#include <smc/core/component.h>
#include <memory>
#include <string>
#include <vector>

namespace smc {

/// A scalar command signal. Implementations are immutable; value() does not allocate.
class Reference {
 public:
  virtual ~Reference() = default;
  /// Registry name ("step", "ramp_hold", "sine", "table").
  virtual std::string name() const = 0;
  /// r(t) for t ≥ 0.
  virtual double value(double t) const = 0;
};

/// A command signal as a component (one file in framework/src/references/).
using ReferenceComponent = Component<std::unique_ptr<Reference>>;

/// Every command signal, sorted by name.
const std::vector<ReferenceComponent>& references();

/// r = `initial` before `start`, `amplitude` from then on.
/// @throws ParameterError for non-finite values or start < 0.
std::unique_ptr<Reference> make_step_reference(double amplitude, double start = 0.0,
                                               double initial = 0.0);

/// r = rate · min(t, hold_after): a ramp that holds its value from `hold_after` on.
/// @throws ParameterError for non-finite values or hold_after < 0.
std::unique_ptr<Reference> make_ramp_hold_reference(double rate, double hold_after);

/// r = offset + amplitude · sin(2π f t + phase).
/// @throws ParameterError for non-finite values or f < 0.
std::unique_ptr<Reference> make_sine_reference(double amplitude, double frequency_hz,
                                               double phase_rad = 0.0, double offset = 0.0);

/// Piecewise linear through (times[i], values[i]); held constant before the first and after the
/// last point.
/// @throws ParameterError unless there is at least one point, the sizes agree, the times are
///         finite and strictly increasing and the values finite.
std::unique_ptr<Reference> make_table_reference(std::vector<double> times,
                                                std::vector<double> values);

}  // namespace smc
