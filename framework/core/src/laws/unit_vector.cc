// The Ryan-Corless unit-vector law of the paper (Eqs. 15-23).
#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/component.h>
#include <smc/core/law_design.h>
#include <smc/core/reaching_law.h>
#include <smc/core/uncertainty.h>
#include <smc/core/unit_vector_law.h>
#include <smc/linalg/lyap.h>
#include <cmath>

#include "sim/small_product.h"

namespace smc {

namespace {

constexpr const char* kName = "unit_vector";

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
  std::string name() const override { return kName; }
  Eigen::Index size() const override { return lambda_.rows(); }
  const Eigen::MatrixXd& Phi() const override { return lambda_; }
  void psi(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    detail::multiply(P1_, s.data(), v_.data());
    const double gain = -rho_ * smoothing.unit_gain(euclidean_norm(v_));
    for (Eigen::Index i = 0; i < v_.size(); ++i) psi(i) = gain * v_(i);
  }

  // u = L x + ρ N x / (‖M x‖ + δ) with the paper's own L = −Θ T2 T, and ρ from Eq. 22.
  LawDesign design(const LawDesignContext& c) const override {
    const UnitVectorGains g = unit_vector_law(c.regular_form, c.surface.K, lambda_);
    LawDesign d;
    // The unit vector M x / |M x| as the configured smoothing makes it (Eq. 23: / (|M x| + delta)).
    d.formula = "u = L x + rho N x / |M x|, smoothed";
    d.matrices = {
        {"lambda3_star", "Lambda3*", g.Lambda3_star, TermAxis::kSliding, TermAxis::kSliding, false},
        {"P1", "P1", g.P1, TermAxis::kSliding, TermAxis::kSliding, true},
        {"M", "M = P1 G", g.M, TermAxis::kSliding, TermAxis::kStates, true},
        {"N", "N = -B2^-1 M", g.N, TermAxis::kInputs, TermAxis::kStates, true},
    };
    d.scalars = {{"rho", rho_}, {"lyapunov_residual", g.lyapunov_residual}};
    d.L = g.L;
    const Eigen::MatrixXd W = (c.surface.G * c.model.B).inverse();
    d.switching_peak = rho_ * W.rowwise().norm();
    if (c.uncertainty) d.rho_bound = rho_from_bounds(c.model.B, g.L, *c.uncertainty);
    return d;
  }

 private:
  Eigen::MatrixXd lambda_;
  double rho_;
  Eigen::MatrixXd P1_;
  mutable Eigen::VectorXd v_;  // Work space: no allocation per sample.
};

// Λ3* from m diagonal entries or an m×m matrix.
Eigen::MatrixXd lambda_matrix(const ParameterSet& p, Eigen::Index m) {
  const ParameterValue& value = p.at("lambda");
  Eigen::MatrixXd given;
  if (const double* d = std::get_if<double>(&value)) {
    given = Eigen::MatrixXd::Constant(1, 1, *d);
  } else if (const auto* v = std::get_if<Eigen::VectorXd>(&value)) {
    given = *v;
  } else {
    given = p.matrix("lambda");
  }
  if (given.cols() == 1 && given.rows() == m) return given.col(0).asDiagonal();
  if (given.rows() != m || given.cols() != m) {
    throw ParameterError(kName, "lambda",
                         "must have " + plural(m, "entry") +
                             " (one per sliding variable) or be a " + std::to_string(m) + "x" +
                             std::to_string(m) + " matrix; got " + describe(value));
  }
  return given;
}

}  // namespace

std::unique_ptr<ReachingLaw> make_unit_vector_reaching(const Eigen::MatrixXd& Lambda3_star,
                                                       double rho) {
  check_reaching_dynamics(Lambda3_star);
  if (!std::isfinite(rho) || rho < 0.0) {
    throw ParameterError(
        kName, "rho",
        "must be >= 0 and finite (0 keeps the linear part only), got " + format_number(rho));
  }
  return std::make_unique<UnitVectorReaching>(Lambda3_star, rho);
}

namespace reaching_law {

const ReachingLawComponent& unit_vector_component() {
  static const ReachingLawComponent c{
      {kName,
       "Ryan-Corless unit vector, s' = Lambda3* s - rho P1 s / |P1 s| (Eqs. 15-23)",
       {{"lambda",
         ParameterKind::kMatrix,
         "Λ3*, the Hurwitz reaching dynamics: m diagonal entries or an m×m matrix",
         "1/s",
         std::nullopt,
         {ParameterKind::kVector, ParameterKind::kScalar}},
        {"rho",
         ParameterKind::kScalar,
         "gain ρ of the unit-vector term (0: linear part only)",
         "",
         std::nullopt,
         {}}},
       parameter_set({{"lambda", -3.0}, {"rho", 1.5}})},
      [](const ParameterSet& p, Eigen::Index m) {
        return make_unit_vector_reaching(lambda_matrix(p, m), p.scalar("rho"));
      }};
  return c;
}

}  // namespace reaching_law

}  // namespace smc
