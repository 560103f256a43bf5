// The exact discontinuous primitives v / |v| and sgn v.
#include <smc/core/component.h>
#include <smc/core/smoothing.h>

#include "smoothings/smoothing_detail.h"

namespace smc {

namespace {

class NoSmoothing final : public Smoothing {
 public:
  std::string name() const override { return "none"; }
  double width() const override { return 0.0; }
  double unit_gain(double norm) const override { return norm > 0.0 ? 1.0 / norm : 0.0; }
  double sign(double v) const override { return detail::sgn(v); }
};

}  // namespace

std::unique_ptr<Smoothing> make_no_smoothing() {
  return std::make_unique<NoSmoothing>();
}

namespace smoothing {

const SmoothingComponent& none_component() {
  static const SmoothingComponent c{
      {"none", "the exact discontinuous primitives v/|v| and sgn v", {}, ParameterSet{}},
      [](const ParameterSet&) { return make_no_smoothing(); }};
  return c;
}

}  // namespace smoothing

}  // namespace smc
