// r = rate · min(t, hold_after): a ramp that holds its value.
#include <smc/core/component.h>
#include <smc/core/reference.h>
#include <algorithm>

#include "references/reference_detail.h"

namespace smc {

namespace {

constexpr const char* kName = "ramp_hold";

class RampHold final : public Reference {
 public:
  RampHold(double rate, double hold_after) : rate_(rate), hold_after_(hold_after) {}
  std::string name() const override { return kName; }
  double value(double t) const override { return rate_ * std::clamp(t, 0.0, hold_after_); }

 private:
  double rate_;
  double hold_after_;
};

}  // namespace

std::unique_ptr<Reference> make_ramp_hold_reference(double rate, double hold_after) {
  detail::check_finite(rate, kName, "rate");
  detail::check_finite(hold_after, kName, "hold_after");
  if (hold_after < 0.0) throw ParameterError(kName, "hold_after", "must be >= 0");
  return std::make_unique<RampHold>(rate, hold_after);
}

namespace reference {

const ReferenceComponent& ramp_hold_component() {
  static const ReferenceComponent c{
      {kName,
       "r = rate min(t, hold_after): a ramp, then held",
       {{"rate", ParameterKind::kScalar, "slope of the ramp", "output unit/s", std::nullopt, {}},
        {"hold_after", ParameterKind::kScalar, "when the ramp stops, >= 0", "s", std::nullopt, {}}},
       parameter_set({{"rate", 0.5}, {"hold_after", 1.0}})},
      [](const ParameterSet& p) {
        return make_ramp_hold_reference(p.scalar("rate"), p.scalar("hold_after"));
      }};
  return c;
}

}  // namespace reference

}  // namespace smc
