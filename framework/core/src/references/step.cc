// r = 0 before `start`, `value` from then on.
#include <smc/core/component.h>
#include <smc/core/reference.h>

#include "references/reference_detail.h"

namespace smc {

namespace {

constexpr const char* kName = "step";

class Step final : public Reference {
 public:
  Step(double amplitude, double start) : amplitude_(amplitude), start_(start) {}
  std::string name() const override { return kName; }
  double value(double t) const override { return t >= start_ ? amplitude_ : 0.0; }

 private:
  double amplitude_;
  double start_;
};

}  // namespace

std::unique_ptr<Reference> make_step_reference(double amplitude, double start) {
  detail::check_finite(amplitude, kName, "value");
  detail::check_finite(start, kName, "start");
  if (start < 0.0) throw ParameterError(kName, "start", "must be >= 0");
  return std::make_unique<Step>(amplitude, start);
}

namespace reference {

const ReferenceComponent& step_component() {
  static const ReferenceComponent c{
      {kName,
       "r = value from t = start on, 0 before",
       {{"value", ParameterKind::kScalar, "the commanded value", "output unit", std::nullopt, {}},
        {"start", ParameterKind::kScalar, "when the step happens, >= 0", "s", 0.0, {}}}},
      [](const ParameterSet& p) {
        return make_step_reference(p.scalar("value"), p.scalar("start"));
      }};
  return c;
}

}  // namespace reference

}  // namespace smc
