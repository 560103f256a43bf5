// r = `initial` before `start`, `value` from then on.
#include <smc/core/component.h>
#include <smc/core/reference.h>

#include "references/reference_detail.h"

namespace smc {

namespace {

constexpr const char* kName = "step";

class Step final : public Reference {
 public:
  Step(double amplitude, double start, double initial)
      : amplitude_(amplitude), start_(start), initial_(initial) {}
  std::string name() const override { return kName; }
  double value(double t) const override { return t >= start_ ? amplitude_ : initial_; }

 private:
  double amplitude_;
  double start_;
  double initial_;
};

}  // namespace

std::unique_ptr<Reference> make_step_reference(double amplitude, double start, double initial) {
  detail::check_finite(amplitude, kName, "value");
  detail::check_finite(start, kName, "start");
  detail::check_finite(initial, kName, "initial");
  if (start < 0.0) throw ParameterError(kName, "start", "must be >= 0");
  return std::make_unique<Step>(amplitude, start, initial);
}

namespace reference {

const ReferenceComponent& step_component() {
  static const ReferenceComponent c{
      {kName,
       "r = value from t = start on, initial before",
       {{"value", ParameterKind::kScalar, "the commanded value", "output unit", std::nullopt, {}},
        {"start", ParameterKind::kScalar, "when the step happens, >= 0", "s", 0.0, {}},
        {"initial", ParameterKind::kScalar, "the command before the step", "output unit", 0.0, {}}},
       parameter_set({{"value", 1.0}})},
      [](const ParameterSet& p) {
        return make_step_reference(p.scalar("value"), p.scalar("start"), p.scalar("initial"));
      }};
  return c;
}

}  // namespace reference

}  // namespace smc
