// Adaptive switching gain (Plestan, Shtessel, Brégeault & Poznyak 2010):
// s' = -q s - K sgn s, K' = gamma |s| sgn(|s| - epsilon), k_min <= K <= k_max, per channel.
// K grows while |s| is outside the band epsilon and decays inside it, so that it settles near
// the level the disturbance needs instead of its worst-case bound.
#include <smc/base/format.h>
#include <smc/core/component.h>
#include <smc/core/law_design.h>
#include <smc/core/parameters.h>
#include <smc/core/reaching_law.h>
#include <algorithm>
#include <cmath>
#include <optional>

#include "laws/diagonal_law.h"

namespace smc {

namespace {

constexpr const char* kName = "adaptive_gain";

// K_i is integrated by forward Euler at the control samples, as super-twisting's w, then held
// in [k_min_i, k_max_i]: the floor stands for Plestan's μ (which keeps K positive), the
// ceiling is the optional worst-case bound (kMaxGain when none is given, to stay finite).
class AdaptiveGain final : public detail::DiagonalLaw {
 public:
  AdaptiveGain(const Eigen::VectorXd& k0, const Eigen::VectorXd& gamma,
               const Eigen::VectorXd& epsilon, const Eigen::VectorXd& k_min,
               const std::optional<Eigen::VectorXd>& k_max, const Eigen::VectorXd& q)
      : DiagonalLaw(-q),
        k0_(k0),
        gamma_(gamma),
        epsilon_(epsilon),
        k_min_(k_min),
        k_max_(k_max ? *k_max : Eigen::VectorXd::Constant(k0.size(), kMaxGain)),
        has_ceiling_(k_max.has_value()),
        k_(k0) {}

  std::string name() const override { return kName; }

  void psi(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    for (Eigen::Index i = 0; i < s.size(); ++i) psi(i) = -k_(i) * smoothing.sign(s(i));
  }

  void advance(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& /*smoothing*/,
               double Ts) override {
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      const double a = std::abs(s(i));
      const double direction = a > epsilon_(i) ? 1.0 : (a < epsilon_(i) ? -1.0 : 0.0);
      const double k = k_(i) + Ts * gamma_(i) * a * direction;
      k_(i) = std::min(std::max(k, k_min_(i)), k_max_(i));
    }
  }

  void reset() override { k_ = k0_; }

  // K starts at k0, advances by forward Euler after each sample, held in [k_min, k_max].
  CodeModel code_model() const override {
    CodeModel model;
    model.kind = kName;
    model.add("k0", k0_).add("gamma", gamma_).add("epsilon", epsilon_).add("k_min", k_min_);
    model.add("k_max", k_max_);
    return model;
  }

  // With a ceiling, every sign pattern of s occurs at K = k_max: input i peaks at
  // Σ_j |(G B)⁻¹_ij| k_max_j. Without one the gain has no bound to report.
  LawDesign design(const LawDesignContext& c) const override {
    LawDesign d = ReachingLaw::design(c);
    d.formula =
        "s' = Phi s - K sgn s, K' = gamma |s| sgn(|s| - epsilon) in [k_min, k_max], "
        "u = L x + (G B)^-1 (-K sgn s)";
    if (has_ceiling_) d.switching_peak = (c.surface.G * c.model.B).inverse().cwiseAbs() * k_max_;
    return d;
  }

 private:
  Eigen::VectorXd k0_, gamma_, epsilon_, k_min_, k_max_;
  bool has_ceiling_;
  Eigen::VectorXd k_;  // The adapted gain K, one per channel.
};

// Every entry of `v` on the right side of `bound`: at most it (`at_most`) or at least it.
void check_order(const Eigen::VectorXd& v, const Eigen::VectorXd& bound, bool at_most,
                 const std::string& parameter, const std::string& bound_name) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (at_most ? v(i) > bound(i) : v(i) < bound(i)) {
      throw ParameterError(kName, parameter,
                           std::string("must be ") + (at_most ? "<= " : ">= ") + bound_name + " (" +
                               format_number(bound(i)) + ") in every channel, got " +
                               format_number(v(i)) +
                               (v.size() > 1 ? " in channel " + std::to_string(i + 1) : ""));
    }
  }
}

std::unique_ptr<ReachingLaw> make_adaptive_gain(const ParameterSet& p, Eigen::Index m) {
  const Eigen::VectorXd k0 = per_channel(p, kName, "k0", m);
  const Eigen::VectorXd gamma = per_channel(p, kName, "gamma", m);
  const Eigen::VectorXd epsilon = per_channel(p, kName, "epsilon", m);
  const Eigen::VectorXd k_min = per_channel(p, kName, "k_min", m);
  const Eigen::VectorXd q = per_channel(p, kName, "q", m);
  std::optional<Eigen::VectorXd> k_max;
  if (p.has("k_max")) k_max = per_channel(p, kName, "k_max", m);
  check_positive(k0, kName, "k0", true);
  check_positive(gamma, kName, "gamma");
  check_positive(epsilon, kName, "epsilon");
  check_positive(k_min, kName, "k_min", true);
  check_positive(q, kName, "q", true);
  if (k_max) {
    check_positive(*k_max, kName, "k_max");
    check_order(*k_max, k_min, false, "k_max", "k_min");
    check_order(k0, *k_max, true, "k0", "k_max");
  }
  check_order(k0, k_min, false, "k0", "k_min");
  return std::make_unique<AdaptiveGain>(k0, gamma, epsilon, k_min, k_max, q);
}

}  // namespace

namespace reaching_law {

const ReachingLawComponent& adaptive_gain_component() {
  static const ReachingLawComponent c{
      {kName,
       "s' = -q s - K sgn s, K' = gamma |s| sgn(|s| - epsilon), k_min <= K <= k_max (K sampled "
       "with the controller)",
       {{"k0",
         ParameterKind::kVector,
         "initial switching gain K(0), k_min <= k0 <= k_max: one number, or one per channel",
         "",
         std::nullopt,
         {ParameterKind::kScalar}},
        {"gamma",
         ParameterKind::kVector,
         "adaptation rate gamma > 0 (K' = gamma |s| outside the band, -gamma |s| inside)",
         "1/s^2",
         std::nullopt,
         {ParameterKind::kScalar}},
        {"epsilon",
         ParameterKind::kVector,
         "band epsilon > 0 on |s|: K grows outside it and decays inside; above the smoothing "
         "width and the sampled sliding band Ts (K + |G B d|)",
         "",
         std::nullopt,
         {ParameterKind::kScalar}},
        {"k_min",
         ParameterKind::kVector,
         "floor k_min >= 0 of K (Plestan's mu)",
         "",
         0.0,
         {ParameterKind::kScalar}},
        {"k_max",
         ParameterKind::kVector,
         "ceiling k_max >= k_min, k_max > 0 of K (the worst-case bound); none: unbounded",
         "",
         std::nullopt,
         {ParameterKind::kScalar},
         true},
        {"q",
         ParameterKind::kVector,
         "linear rate q >= 0 (Phi = -q), as the exponential law's",
         "1/s",
         0.0,
         {ParameterKind::kScalar}}},
       parameter_set({{"k0", 0.5}, {"gamma", 20.0}, {"epsilon", 0.05}, {"k_max", 5.0}})},
      [](const ParameterSet& p, Eigen::Index m) { return make_adaptive_gain(p, m); }};
  return c;
}

}  // namespace reaching_law

}  // namespace smc
