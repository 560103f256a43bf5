#pragma once
// Base for the reaching laws whose linear part Φ is diagonal (often zero).

#include <smc/core/law_design.h>
#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace smc::detail {

class DiagonalLaw : public ReachingLaw {
 public:
  explicit DiagonalLaw(const Eigen::VectorXd& phi) : phi_(phi.asDiagonal()) {}
  Eigen::Index size() const override { return phi_.rows(); }
  const Eigen::MatrixXd& Phi() const override { return phi_; }

 private:
  Eigen::MatrixXd phi_;
};

// ψ = −k sgn s with a diagonal Φ: the constant-rate law (Φ = 0) and the exponential law
// (Φ = −q) differ only in Φ and their name.
class SwitchingRateLaw final : public DiagonalLaw {
 public:
  SwitchingRateLaw(std::string name, const Eigen::VectorXd& k, const Eigen::VectorXd& phi)
      : DiagonalLaw(phi), name_(std::move(name)), k_(k) {}
  std::string name() const override { return name_; }
  void psi(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    for (Eigen::Index i = 0; i < s.size(); ++i) psi(i) = -k_(i) * smoothing.sign(s(i));
  }
  // Backward Euler per channel, (1 + T q) s' ∈ s − T k Sgn(s'): the soft threshold of s at
  // T k, divided by 1 + T q. Zero once |s| ≤ T k.
  bool has_implicit_step() const override { return true; }
  bool step_reaches_zero(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
                         double T, bool implicit, Eigen::Ref<Eigen::VectorXd> work) const override {
    if (!implicit) return ReachingLaw::step_reaches_zero(s, smoothing, T, false, work);
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      if (std::abs(s(i)) > T * k_(i)) return false;
    }
    return true;
  }
  void implicit_step(const Eigen::Ref<const Eigen::VectorXd>& s, double T,
                     Eigen::Ref<Eigen::VectorXd> s_next) override {
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      const double shrunk = std::max(std::abs(s(i)) - T * k_(i), 0.0);
      s_next(i) = std::copysign(shrunk, s(i)) / (1.0 - T * Phi()(i, i));
    }
  }
  // ψ_i = −k_i sgn(s_i); Φ is in the controller's L already.
  CodeModel code_model() const override {
    CodeModel model;
    model.kind = "switching_rate";
    model.add("k", k_);
    return model;
  }
  // Every sign pattern of s occurs: input i peaks at Σ_j |(G B)⁻¹_ij| k_j.
  LawDesign design(const LawDesignContext& c) const override {
    LawDesign d = ReachingLaw::design(c);
    d.switching_peak = (c.surface.G * c.model.B).inverse().cwiseAbs() * k_;
    return d;
  }

 private:
  std::string name_;
  Eigen::VectorXd k_;
};

}  // namespace smc::detail
