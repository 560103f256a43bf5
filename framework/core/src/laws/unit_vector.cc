// The Ryan-Corless unit-vector law of the paper (Eqs. 15-23).
#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/component.h>
#include <smc/core/law_design.h>
#include <smc/core/reaching_law.h>
#include <smc/core/uncertainty.h>
#include <smc/core/unit_vector_law.h>
#include <smc/linalg/lyap.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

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

  bool has_implicit_step() const override { return true; }
  bool step_reaches_zero(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
                         double T, bool implicit, Eigen::Ref<Eigen::VectorXd> work) const override;
  void prepare_implicit(double T) override;
  void implicit_step(const Eigen::Ref<const Eigen::VectorXd>& s, double T,
                     Eigen::Ref<Eigen::VectorXd> s_next) override;
  // ψ = −ρ g(‖P1 s‖) P1 s; Λ3* is in the controller's L already.
  CodeModel code_model() const override {
    CodeModel model;
    model.kind = kName;
    model.add("P1", P1_).add("rho", rho_);
    return model;
  }
  int implicit_iterations() const override { return iterations_; }
  int implicit_iteration_bound() const override { return bound_; }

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
  // The implicit step: (I − T Λ)⁻¹, P1 = U diag(p) Uᵀ, the secular equation's λ_i = p_i⁻²,
  // and work space.
  Eigen::MatrixXd linear_step_, U_;
  Eigen::VectorXd p_, lambda_sq_, c_, z_;
  int iterations_ = 0, bound_ = 0;
  double secular(double r, double Trho, double* slope) const;
};

void UnitVectorReaching::prepare_implicit(double T) {
  const Eigen::Index m = lambda_.rows();
  linear_step_ = (Eigen::MatrixXd::Identity(m, m) - T * lambda_).inverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(P1_);
  U_ = eig.eigenvectors();
  p_ = eig.eigenvalues();
  lambda_sq_ = p_.cwiseInverse().cwiseAbs2();
  c_.resize(m);
  z_.resize(m);
  // Bisection alone halves a bracket of relative width λmax / λmin − 1 down to one ulp.
  bound_ =
      64 + static_cast<int>(std::ceil(std::log2(lambda_sq_.maxCoeff() / lambda_sq_.minCoeff())));
}

// The implicit step is zero while ‖P1⁻¹ (I − T Λ)⁻¹ s‖ ≤ T ρ (after prepare_implicit(T)).
bool UnitVectorReaching::step_reaches_zero(const Eigen::Ref<const Eigen::VectorXd>& s,
                                           const Smoothing& smoothing, double T, bool implicit,
                                           Eigen::Ref<Eigen::VectorXd> work) const {
  if (!implicit) return ReachingLaw::step_reaches_zero(s, smoothing, T, false, work);
  work.noalias() = linear_step_ * s;
  double norm2 = 0.0;
  for (Eigen::Index i = 0; i < work.size(); ++i) {
    const double c = U_.col(i).dot(work) / p_(i);
    norm2 += c * c;
  }
  return std::sqrt(norm2) <= T * rho_;
}

// Σ c_i² / (λ_i r + Tρ)² − 1 and its slope in r.
double UnitVectorReaching::secular(double r, double Trho, double* slope) const {
  double f = -1.0, df = 0.0;
  for (Eigen::Index i = 0; i < c_.size(); ++i) {
    const double d = lambda_sq_(i) * r + Trho;
    const double q = c_(i) * c_(i) / (d * d);
    f += q;
    df -= 2.0 * q * lambda_sq_(i) / d;
  }
  *slope = df;
  return f;
}

// The linear part by backward Euler, ŝ = (I − T Λ)⁻¹ s, then the unit-vector part exactly:
// z ∈ ŝ − T ρ P1 ∂‖P1 z‖. In v = P1 z this is P1⁻² v + T ρ ∂‖v‖ ∋ P1⁻¹ ŝ, the optimality
// condition of a strongly convex problem: v = 0 while ‖P1⁻¹ ŝ‖ ≤ T ρ; otherwise, in P1's
// eigenvectors, v_i = c_i / (λ_i + T ρ / r) with r = ‖v‖ the one root of the decreasing
// Σ c_i² / (λ_i r + T ρ)² = 1 in [(‖c‖ − T ρ) / λmax, (‖c‖ − T ρ) / λmin]: Newton's steps kept
// in that bracket, bisection where they leave it.
void UnitVectorReaching::implicit_step(const Eigen::Ref<const Eigen::VectorXd>& s, double T,
                                       Eigen::Ref<Eigen::VectorXd> s_next) {
  iterations_ = 0;
  z_.noalias() = linear_step_ * s;
  c_.noalias() = U_.transpose() * z_;
  c_.array() /= p_.array();  // c = Uᵀ P1⁻¹ ŝ.
  const double Trho = T * rho_, norm = c_.norm();
  if (norm <= Trho) {
    s_next.setZero();
    return;
  }
  double lo = (norm - Trho) / lambda_sq_.maxCoeff(), hi = (norm - Trho) / lambda_sq_.minCoeff();
  // The function is convex and decreasing: from the right of the root a Newton step lands on
  // its left, and from the left Newton's steps rise to it monotonically and quadratically.
  // The bound caps the loop whatever rounding does.
  const double eps = std::numeric_limits<double>::epsilon();
  double r = 0.5 * (lo + hi), slope = 0.0;
  while (iterations_ < bound_) {
    ++iterations_;
    const double f = secular(r, Trho, &slope);
    if (f == 0.0) break;
    (f > 0.0 ? lo : hi) = r;
    if (hi - lo <= 4.0 * eps * hi) break;
    const double newton = r - f / slope;
    const double next = newton > lo && newton < hi ? newton : 0.5 * (lo + hi);
    const bool converged = std::abs(next - r) <= 2.0 * eps * r;
    r = next;
    if (converged) break;
  }
  for (Eigen::Index i = 0; i < c_.size(); ++i) {
    c_(i) = c_(i) / (lambda_sq_(i) + Trho / r) / p_(i);  // P1⁻¹ v, in the eigenvectors.
  }
  s_next.noalias() = U_ * c_;
}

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
       "Ryan-Corless unit vector, s' = Lambda3* s - rho P1 s / |P1 s| (Eqs. 15-23; implicit: an "
       "exact step onto s = 0)",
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
