// The paper's Eq. 23: v / (|v| + delta).
#include <smc/core/component.h>
#include <smc/core/smoothing.h>

#include "smoothings/smoothing_detail.h"

namespace smc {

namespace {

constexpr const char* kName = "unit_vector_delta";

class UnitVectorDelta final : public Smoothing {
 public:
  explicit UnitVectorDelta(double delta) : delta_(delta) {}
  std::string name() const override { return kName; }
  double width() const override { return delta_; }
  // 0 at norm 0: the vector it scales is then 0, and 0·(1/δ) must not become 0·inf.
  double unit_gain(double norm) const override { return norm > 0.0 ? 1.0 / (norm + delta_) : 0.0; }
  double sign(double v) const override {
    const double d = std::abs(v) + delta_;
    return d > 0.0 ? v / d : 0.0;
  }

 private:
  double delta_;
};

}  // namespace

std::unique_ptr<Smoothing> make_unit_vector_delta(double delta) {
  detail::check_width(delta, kName, true, "0 is the exact law");
  return std::make_unique<UnitVectorDelta>(delta);
}

namespace smoothing {

const SmoothingComponent& unit_vector_delta_component() {
  static const SmoothingComponent c{
      {kName,
       "v / (|v| + delta), the paper's Eq. 23 (delta >= 0)",
       {{"delta",
         ParameterKind::kScalar,
         "smoothing constant δ >= 0 (0: the exact law)",
         "",
         std::nullopt,
         {}}},
       parameter_set({{"delta", 0.1}})},
      [](const ParameterSet& p) { return make_unit_vector_delta(p.scalar("delta")); }};
  return c;
}

}  // namespace smoothing

}  // namespace smc
