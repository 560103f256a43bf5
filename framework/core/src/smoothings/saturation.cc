// Boundary layer: v / max(|v|, delta), sat(v / delta).
#include <smc/core/component.h>
#include <smc/core/smoothing.h>
#include <algorithm>

#include "smoothings/smoothing_detail.h"

namespace smc {

namespace {

constexpr const char* kName = "saturation";

class Saturation final : public Smoothing {
 public:
  explicit Saturation(double phi) : phi_(phi) {}
  std::string name() const override { return kName; }
  double width() const override { return phi_; }
  double unit_gain(double norm) const override {
    return norm > 0.0 ? 1.0 / std::max(norm, phi_) : 0.0;
  }
  double sign(double v) const override { return std::clamp(v / phi_, -1.0, 1.0); }

 private:
  double phi_;
};

}  // namespace

std::unique_ptr<Smoothing> make_saturation(double phi) {
  detail::check_width(phi, kName, false, "the boundary layer's width");
  return std::make_unique<Saturation>(phi);
}

namespace smoothing {

const SmoothingComponent& saturation_component() {
  static const SmoothingComponent c{
      {kName,
       "boundary layer: v / max(|v|, delta), sat(v / delta) (delta > 0)",
       {{"delta", ParameterKind::kScalar, "boundary-layer width φ > 0", "", std::nullopt, {}}},
       parameter_set({{"delta", 0.1}})},
      [](const ParameterSet& p) { return make_saturation(p.scalar("delta")); }};
  return c;
}

}  // namespace smoothing

}  // namespace smc
