// Power-rate reaching: s' = -k |s|^alpha sgn s.
#include <smc/base/format.h>
#include <smc/core/component.h>
#include <smc/core/reaching_law.h>
#include <cmath>

#include "laws/diagonal_law.h"

namespace smc {

namespace {

constexpr const char* kName = "power_rate";

class PowerRate final : public detail::DiagonalLaw {
 public:
  PowerRate(const Eigen::VectorXd& k, double alpha)
      : DiagonalLaw(Eigen::VectorXd::Zero(k.size())), k_(k), alpha_(alpha) {}
  std::string name() const override { return kName; }
  void psi(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      psi(i) = -k_(i) * std::pow(std::abs(s(i)), alpha_) * smoothing.sign(s(i));
    }
  }
  CodeModel code_model() const override {
    CodeModel model;
    model.kind = kName;
    model.add("k", k_).add("alpha", alpha_);
    return model;
  }

 private:
  Eigen::VectorXd k_;
  double alpha_;
};

}  // namespace

std::unique_ptr<ReachingLaw> make_power_rate_reaching(const Eigen::VectorXd& k, double alpha) {
  check_positive(k, kName, "k");
  if (!(alpha > 0.0 && alpha < 1.0)) {
    throw ParameterError(
        kName, "alpha",
        "must lie in (0, 1) for finite-time reaching, e.g. 0.5; got " + format_number(alpha));
  }
  return std::make_unique<PowerRate>(k, alpha);
}

namespace reaching_law {

const ReachingLawComponent& power_rate_component() {
  static const ReachingLawComponent c{
      {kName,
       "s' = -k |s|^alpha sgn s, 0 < alpha < 1",
       {{"k",
         ParameterKind::kVector,
         "gain k > 0: one number, or one per sliding variable",
         "",
         std::nullopt,
         {ParameterKind::kScalar}},
        {"alpha", ParameterKind::kScalar, "exponent, 0 < alpha < 1", "", std::nullopt, {}}},
       parameter_set({{"k", 1.0}, {"alpha", 0.5}})},
      [](const ParameterSet& p, Eigen::Index m) {
        return make_power_rate_reaching(per_channel(p, kName, "k", m), p.scalar("alpha"));
      }};
  return c;
}

}  // namespace reaching_law

}  // namespace smc
