#include <smc/error.h>
#include <smc/format.h>
#include <smc/linalg/lyap.h>
#include <smc/reaching_law.h>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "sim/small_product.h"

namespace smc {

namespace {

void check_positive(const Eigen::VectorXd& v, const std::string& what, bool zero_ok = false) {
  if (v.size() == 0) throw InvalidArgument(what + " is empty");
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v(i)) || v(i) < 0.0 || (!zero_ok && v(i) == 0.0)) {
      throw InvalidArgument(what + " must be " + (zero_ok ? ">= 0" : "> 0") +
                            " and finite in every channel, got " + format_number(v(i)) +
                            " in channel " + std::to_string(i + 1));
    }
  }
}

// Base for the laws whose Φ is a diagonal (often zero) matrix.
class DiagonalLaw : public ReachingLaw {
 public:
  explicit DiagonalLaw(const Eigen::VectorXd& phi) : phi_(phi.asDiagonal()) {}
  Eigen::Index size() const override { return phi_.rows(); }
  const Eigen::MatrixXd& Phi() const override { return phi_; }

 private:
  Eigen::MatrixXd phi_;
};

// v.norm(), read entry by entry for up to three entries, where Eigen sums the squares in order
// too: a packet load of entries just stored one by one would stall on store forwarding.
double euclidean_norm(const Eigen::VectorXd& v) {
  if (v.size() > 3) return v.norm();
  double sum = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) sum += v(i) * v(i);
  return std::sqrt(sum);
}

class UnitVectorReaching final : public ReachingLaw {
 public:
  UnitVectorReaching(const Eigen::MatrixXd& lambda, double rho)
      : lambda_(lambda),
        rho_(rho),
        P1_(linalg::lyap(lambda.transpose(),
                         Eigen::MatrixXd::Identity(lambda.rows(), lambda.rows()))),
        v_(lambda.rows()) {}
  std::string name() const override { return "unit_vector"; }
  Eigen::Index size() const override { return lambda_.rows(); }
  const Eigen::MatrixXd& Phi() const override { return lambda_; }
  void psi(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    detail::multiply(P1_, s.data(), v_.data());
    psi = (-rho_ * smoothing.unit_gain(euclidean_norm(v_))) * v_;
  }

 private:
  Eigen::MatrixXd lambda_;
  double rho_;
  detail::RowMatrix P1_;
  mutable Eigen::VectorXd v_;  // Work space: no allocation per sample.
};

class ConstantRate final : public DiagonalLaw {
 public:
  explicit ConstantRate(const Eigen::VectorXd& k)
      : DiagonalLaw(Eigen::VectorXd::Zero(k.size())), k_(k) {}
  std::string name() const override { return "constant_rate"; }
  void psi(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    for (Eigen::Index i = 0; i < s.size(); ++i) psi(i) = -k_(i) * smoothing.sign(s(i));
  }

 private:
  Eigen::VectorXd k_;
};

class Exponential final : public DiagonalLaw {
 public:
  Exponential(const Eigen::VectorXd& k, const Eigen::VectorXd& q) : DiagonalLaw(-q), k_(k) {}
  std::string name() const override { return "exponential"; }
  void psi(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    for (Eigen::Index i = 0; i < s.size(); ++i) psi(i) = -k_(i) * smoothing.sign(s(i));
  }

 private:
  Eigen::VectorXd k_;
};

class PowerRate final : public DiagonalLaw {
 public:
  PowerRate(const Eigen::VectorXd& k, double alpha)
      : DiagonalLaw(Eigen::VectorXd::Zero(k.size())), k_(k), alpha_(alpha) {}
  std::string name() const override { return "power_rate"; }
  void psi(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      psi(i) = -k_(i) * std::pow(std::abs(s(i)), alpha_) * smoothing.sign(s(i));
    }
  }

 private:
  Eigen::VectorXd k_;
  double alpha_;
};

class SuperTwisting final : public DiagonalLaw {
 public:
  SuperTwisting(const Eigen::VectorXd& k1, const Eigen::VectorXd& k2)
      : DiagonalLaw(Eigen::VectorXd::Zero(k1.size())),
        k1_(k1),
        k2_(k2),
        w_(Eigen::VectorXd::Zero(k1.size())) {}
  std::string name() const override { return "super_twisting"; }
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

 private:
  Eigen::VectorXd k1_;
  Eigen::VectorXd k2_;
  Eigen::VectorXd w_;
};

}  // namespace

std::unique_ptr<ReachingLaw> make_unit_vector_reaching(const Eigen::MatrixXd& Lambda3_star,
                                                       double rho) {
  if (Lambda3_star.rows() == 0 || Lambda3_star.rows() != Lambda3_star.cols() ||
      !Lambda3_star.allFinite()) {
    throw InvalidArgument("unit_vector: Λ3* must be a finite, non-empty square matrix");
  }
  if (!std::isfinite(rho) || rho < 0.0) {
    throw InvalidArgument("unit_vector: rho must be >= 0 and finite, got " + format_number(rho));
  }
  const Eigen::VectorXcd eig = Lambda3_star.eigenvalues();
  if (eig.real().maxCoeff() >= 0.0) {
    throw DesignError("unit_vector: Λ3* must be Hurwitz; its eigenvalues are " +
                      format_complex_list(eig));
  }
  return std::make_unique<UnitVectorReaching>(Lambda3_star, rho);
}

std::unique_ptr<ReachingLaw> make_constant_rate_reaching(const Eigen::VectorXd& k) {
  check_positive(k, "constant_rate: k");
  return std::make_unique<ConstantRate>(k);
}

std::unique_ptr<ReachingLaw> make_exponential_reaching(const Eigen::VectorXd& k,
                                                       const Eigen::VectorXd& q) {
  check_positive(k, "exponential: k", true);
  check_positive(q, "exponential: q");
  if (k.size() != q.size()) throw InvalidArgument("exponential: k and q differ in size");
  return std::make_unique<Exponential>(k, q);
}

std::unique_ptr<ReachingLaw> make_power_rate_reaching(const Eigen::VectorXd& k, double alpha) {
  check_positive(k, "power_rate: k");
  if (!(alpha > 0.0 && alpha < 1.0)) {
    throw InvalidArgument("power_rate: alpha must lie in (0, 1) for finite-time reaching, got " +
                          format_number(alpha));
  }
  return std::make_unique<PowerRate>(k, alpha);
}

std::unique_ptr<ReachingLaw> make_super_twisting_reaching(const Eigen::VectorXd& k1,
                                                          const Eigen::VectorXd& k2) {
  check_positive(k1, "super_twisting: k1");
  check_positive(k2, "super_twisting: k2");
  if (k1.size() != k2.size()) throw InvalidArgument("super_twisting: k1 and k2 differ in size");
  return std::make_unique<SuperTwisting>(k1, k2);
}

}  // namespace smc
