// Double-power reaching: s' = -k1 |s|^alpha1 sgn s - k2 |s|^alpha2 sgn s, 0 < alpha1 < 1 < alpha2.
// The |s|^alpha2 term dominates far from the surface and the |s|^alpha1 term near it, so the
// reaching time of each channel is bounded whatever s(0) is (fixed-time reaching):
// T < 1 / (k1 (1 - alpha1)) + 1 / (k2 (alpha2 - 1)).
#include <smc/base/format.h>
#include <smc/core/component.h>
#include <smc/core/reaching_law.h>
#include <cmath>

#include "laws/diagonal_law.h"

namespace smc {

namespace {

constexpr const char* kName = "double_power";

class DoublePower final : public detail::DiagonalLaw {
 public:
  DoublePower(const Eigen::VectorXd& k1, const Eigen::VectorXd& k2, double alpha1, double alpha2)
      : DiagonalLaw(Eigen::VectorXd::Zero(k1.size())),
        k1_(k1),
        k2_(k2),
        alpha1_(alpha1),
        alpha2_(alpha2) {}
  std::string name() const override { return kName; }
  void psi(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      const double a = std::abs(s(i));
      psi(i) =
          -(k1_(i) * std::pow(a, alpha1_) + k2_(i) * std::pow(a, alpha2_)) * smoothing.sign(s(i));
    }
  }
  CodeModel code_model() const override {
    CodeModel model;
    model.kind = kName;
    model.add("k1", k1_).add("k2", k2_).add("alpha1", alpha1_).add("alpha2", alpha2_);
    return model;
  }

 private:
  Eigen::VectorXd k1_;
  Eigen::VectorXd k2_;
  double alpha1_;
  double alpha2_;
};

}  // namespace

std::unique_ptr<ReachingLaw> make_double_power_reaching(const Eigen::VectorXd& k1,
                                                        const Eigen::VectorXd& k2, double alpha1,
                                                        double alpha2) {
  check_positive(k1, kName, "k1");
  check_positive(k2, kName, "k2");
  if (k1.size() != k2.size()) {
    throw ParameterError(kName, "k2",
                         "must have as many entries as k1 (" + std::to_string(k1.size()) +
                             "), got " + std::to_string(k2.size()));
  }
  if (!(alpha1 > 0.0 && alpha1 < 1.0)) {
    throw ParameterError(kName, "alpha1",
                         "must lie in (0, 1), e.g. 0.5; got " + format_number(alpha1));
  }
  // Above 10 the far term overflows double precision already at |s| ~ 1e30.
  if (!(alpha2 > 1.0 && alpha2 <= 10.0)) {
    throw ParameterError(kName, "alpha2",
                         "must lie in (1, 10], e.g. 1.5; got " + format_number(alpha2));
  }
  return std::make_unique<DoublePower>(k1, k2, alpha1, alpha2);
}

namespace reaching_law {

const ReachingLawComponent& double_power_component() {
  static const ReachingLawComponent c{
      {kName,
       "s' = -k1 |s|^alpha1 sgn s - k2 |s|^alpha2 sgn s, 0 < alpha1 < 1 < alpha2 (fixed time)",
       {{"k1",
         ParameterKind::kVector,
         "gain k1 > 0 of the |s|^alpha1 term, one or one per channel",
         "",
         std::nullopt,
         {ParameterKind::kScalar}},
        {"k2",
         ParameterKind::kVector,
         "gain k2 > 0 of the |s|^alpha2 term, one or one per channel",
         "",
         std::nullopt,
         {ParameterKind::kScalar}},
        {"alpha1",
         ParameterKind::kScalar,
         "exponent near the surface, 0 < alpha1 < 1",
         "",
         0.5,
         {}},
        {"alpha2", ParameterKind::kScalar, "exponent far from it, 1 < alpha2 <= 10", "", 1.5, {}}},
       parameter_set({{"k1", 1.0}, {"k2", 1.0}})},
      [](const ParameterSet& p, Eigen::Index m) {
        return make_double_power_reaching(per_channel(p, kName, "k1", m),
                                          per_channel(p, kName, "k2", m), p.scalar("alpha1"),
                                          p.scalar("alpha2"));
      }};
  return c;
}

}  // namespace reaching_law

}  // namespace smc
