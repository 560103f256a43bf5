// Hyperbolic tangent: tanh(|v| / delta) v / |v|, tanh(v / delta).
#include <smc/core/component.h>
#include <smc/core/smoothing.h>
#include <cmath>

#include "smoothings/smoothing_detail.h"

namespace smc {

namespace {

constexpr const char* kName = "tanh";

class Tanh final : public Smoothing {
 public:
  explicit Tanh(double epsilon) : epsilon_(epsilon) {}
  std::string name() const override { return kName; }
  double width() const override { return epsilon_; }
  double unit_gain(double norm) const override {
    // tanh(r/ε)/r → 1/ε as r → 0; use the series below 1e-4 ε to avoid 0/0.
    if (!(norm > 0.0)) return 0.0;
    const double r = norm / epsilon_;
    if (r < 1e-4) return (1.0 - r * r / 3.0) / epsilon_;
    return std::tanh(r) / norm;
  }
  double sign(double v) const override { return std::tanh(v / epsilon_); }

 private:
  double epsilon_;
};

}  // namespace

std::unique_ptr<Smoothing> make_tanh(double epsilon) {
  detail::check_width(epsilon, kName, false, "the width");
  return std::make_unique<Tanh>(epsilon);
}

namespace smoothing {

const SmoothingComponent& tanh_component() {
  static const SmoothingComponent c{
      {kName,
       "tanh(|v| / delta) v / |v|, tanh(v / delta) (delta > 0)",
       {{"delta", ParameterKind::kScalar, "width ε > 0", "", std::nullopt, {}}},
       parameter_set({{"delta", 0.1}})},
      [](const ParameterSet& p) { return make_tanh(p.scalar("delta")); }};
  return c;
}

}  // namespace smoothing

}  // namespace smc
