// r = offset + amplitude · sin(2π f t + phase).
#include <smc/core/component.h>
#include <smc/core/reference.h>
#include <cmath>
#include <numbers>

#include "references/reference_detail.h"

namespace smc {

namespace {

constexpr const char* kName = "sine";

class Sine final : public Reference {
 public:
  Sine(double amplitude, double frequency, double phase, double offset)
      : amplitude_(amplitude),
        omega_(2.0 * std::numbers::pi * frequency),
        phase_(phase),
        offset_(offset) {}
  std::string name() const override { return kName; }
  double value(double t) const override {
    return offset_ + amplitude_ * std::sin(omega_ * t + phase_);
  }

 private:
  double amplitude_;
  double omega_;
  double phase_;
  double offset_;
};

}  // namespace

std::unique_ptr<Reference> make_sine_reference(double amplitude, double frequency_hz,
                                               double phase_rad, double offset) {
  detail::check_finite(amplitude, kName, "amplitude");
  detail::check_finite(frequency_hz, kName, "frequency_hz");
  detail::check_finite(phase_rad, kName, "phase_deg");
  detail::check_finite(offset, kName, "offset");
  if (frequency_hz < 0.0) throw ParameterError(kName, "frequency_hz", "must be >= 0");
  return std::make_unique<Sine>(amplitude, frequency_hz, phase_rad, offset);
}

namespace reference {

const ReferenceComponent& sine_component() {
  static const ReferenceComponent c{
      {kName,
       "r = offset + amplitude sin(2 pi f t + phase)",
       {{"amplitude", ParameterKind::kScalar, "amplitude", "output unit", std::nullopt, {}},
        {"frequency_hz", ParameterKind::kScalar, "frequency f >= 0", "Hz", std::nullopt, {}},
        {"phase_deg", ParameterKind::kScalar, "phase at t = 0", "deg", 0.0, {}},
        {"offset", ParameterKind::kScalar, "constant added", "output unit", 0.0, {}}},
       parameter_set({{"amplitude", 0.5}, {"frequency_hz", 0.5}})},
      [](const ParameterSet& p) {
        return make_sine_reference(p.scalar("amplitude"), p.scalar("frequency_hz"),
                                   p.scalar("phase_deg") * std::numbers::pi / 180.0,
                                   p.scalar("offset"));
      }};
  return c;
}

}  // namespace reference

}  // namespace smc
