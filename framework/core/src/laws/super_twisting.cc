// Super-twisting: s' = -k1 |s|^(1/2) sgn s + w, w' = -k2 sgn s.
#include <smc/core/component.h>
#include <smc/core/reaching_law.h>
#include <cmath>

#include "laws/diagonal_law.h"

namespace smc {

namespace {

constexpr const char* kName = "super_twisting";

class SuperTwisting final : public detail::DiagonalLaw {
 public:
  SuperTwisting(const Eigen::VectorXd& k1, const Eigen::VectorXd& k2)
      : DiagonalLaw(Eigen::VectorXd::Zero(k1.size())),
        k1_(k1),
        k2_(k2),
        w_(Eigen::VectorXd::Zero(k1.size())) {}
  std::string name() const override { return kName; }
  void psi(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      psi(i) = -k1_(i) * std::sqrt(std::abs(s(i))) * smoothing.sign(s(i)) + w_(i);
    }
  }
  void advance(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
               double Ts) override {
    for (Eigen::Index i = 0; i < s.size(); ++i) w_(i) -= Ts * k2_(i) * smoothing.sign(s(i));
  }
  void reset() override { w_.setZero(); }
  // w starts at 0 and advances by forward Euler after each sample.
  CodeModel code_model() const override {
    CodeModel model;
    model.kind = kName;
    model.add("k1", k1_).add("k2", k2_);
    return model;
  }

  // Backward Euler of s' = −k1 |s|^½ Sgn s + w, w' = −k2 Sgn s, solved per channel in closed
  // form: with a = s + T w, s' = 0 (and Sgn s' = a / (T² k2)) while |a| ≤ T² k2; otherwise
  // |s'| = r² with r² + T k1 r = |a| − T² k2, sgn s' = sgn a.
  bool has_implicit_step() const override { return true; }
  bool step_reaches_zero(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
                         double T, bool implicit, Eigen::Ref<Eigen::VectorXd> work) const override {
    if (!implicit) return ReachingLaw::step_reaches_zero(s, smoothing, T, false, work);
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      if (std::abs(s(i) + T * w_(i)) > T * T * k2_(i)) return false;
    }
    return true;
  }
  void implicit_step(const Eigen::Ref<const Eigen::VectorXd>& s, double T,
                     Eigen::Ref<Eigen::VectorXd> s_next) override {
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      const double a = s(i) + T * w_(i);
      const double reach = T * T * k2_(i);
      if (std::abs(a) <= reach) {
        s_next(i) = 0.0;
        w_(i) -= T * k2_(i) * (a / reach);
        continue;
      }
      const double b = T * k1_(i), c = std::abs(a) - reach;
      const double r = 2.0 * c / (b + std::sqrt(b * b + 4.0 * c));  // The positive root.
      s_next(i) = std::copysign(r * r, a);
      w_(i) -= T * k2_(i) * std::copysign(1.0, a);
    }
  }

 private:
  Eigen::VectorXd k1_;
  Eigen::VectorXd k2_;
  Eigen::VectorXd w_;
};

}  // namespace

std::unique_ptr<ReachingLaw> make_super_twisting_reaching(const Eigen::VectorXd& k1,
                                                          const Eigen::VectorXd& k2) {
  check_positive(k1, kName, "k1");
  check_positive(k2, kName, "k2");
  if (k1.size() != k2.size()) {
    throw ParameterError(kName, "k2", "must have as many entries as k1");
  }
  return std::make_unique<SuperTwisting>(k1, k2);
}

namespace reaching_law {

const ReachingLawComponent& super_twisting_component() {
  static const ReachingLawComponent c{{kName,
                                       "s' = -k1 |s|^(1/2) sgn s + w, w' = -k2 sgn s (w sampled "
                                       "with the controller; implicit: closed form)",
                                       {{"k1",
                                         ParameterKind::kVector,
                                         "gain k1 > 0 of the |s|^1/2 term, one or one per channel",
                                         "",
                                         std::nullopt,
                                         {ParameterKind::kScalar}},
                                        {"k2",
                                         ParameterKind::kVector,
                                         "gain k2 > 0 of the integral term, one or one per channel",
                                         "",
                                         std::nullopt,
                                         {ParameterKind::kScalar}}},
                                       parameter_set({{"k1", 1.5}, {"k2", 1.1}})},
                                      [](const ParameterSet& p, Eigen::Index m) {
                                        return make_super_twisting_reaching(
                                            per_channel(p, kName, "k1", m),
                                            per_channel(p, kName, "k2", m));
                                      }};
  return c;
}

}  // namespace reaching_law

}  // namespace smc
