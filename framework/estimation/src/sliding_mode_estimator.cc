// The sampled sliding-mode observers (sliding_mode_estimator.h).
#include "sliding_mode_estimator.h"

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/linalg/c2d.h>
#include <smc/linalg/pinv.h>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace smc::detail {

std::vector<ParameterSpec> sliding_mode_parameters() {
  return {{"sliding_poles",
           ParameterKind::kComplexVector,
           "the n - p - r stable poles of the sliding motion (eig A11 besides the r invariant "
           "zeros of (A, B, C), which stay); [re, im] pairs for complex ones; empty when "
           "n - p - r = 0",
           "1/s",
           Eigen::VectorXcd(),
           {}},
          {"output_poles",
           ParameterKind::kVector,
           "the p real stable poles of the output error, A22s = diag: one number, or one per "
           "output",
           "1/s",
           std::nullopt,
           {ParameterKind::kScalar}},
          {"rho",
           ParameterKind::kScalar,
           "gain rho >= 0 of the discontinuous output injection: above the largest matched "
           "fault or uncertainty |f| (in input units) it must reject; 0: the linear observer",
           "",
           std::nullopt,
           {}}};
}

SlidingModeInputs read_sliding_mode_inputs(const ParameterSet& p, const EstimatorContext& context,
                                           const std::string& name) {
  const Eigen::Index n = context.model.A.rows(), q = context.C.rows();
  if (context.C.size() == 0) {
    throw InvalidArgument(name + ": needs a measurement (an output matrix C); got none");
  }
  if (context.C.cols() != n) {
    throw InvalidArgument(name + ": C must have n = " + std::to_string(n) + " columns, got " +
                          std::to_string(context.C.rows()) + "x" +
                          std::to_string(context.C.cols()));
  }
  if (!std::isfinite(context.period) || context.period <= 0.0) {
    throw InvalidArgument(name + ": the control period must be finite and > 0, got " +
                          format_number(context.period));
  }
  SlidingModeInputs in;
  in.rho = p.scalar("rho");
  if (!std::isfinite(in.rho) || in.rho < 0.0) {
    throw ParameterError(
        name, "rho",
        "must be >= 0 and finite (0: the linear observer), got " + format_number(in.rho));
  }
  in.output_poles = per_channel(p, name, "output_poles", q);
  for (Eigen::Index i = 0; i < q; ++i) {
    if (!std::isfinite(in.output_poles(i)) || in.output_poles(i) >= 0.0) {
      throw ParameterError(name, "output_poles",
                           "entry " + std::to_string(i + 1) + " = " +
                               format_number(in.output_poles(i)) +
                               " is not stable: the output error poles must be real and < 0");
    }
  }
  const Eigen::VectorXcd zeros =
      observer_invariant_zeros(context.model.A, context.model.B, context.C);
  const Eigen::Index r = zeros.size(), k = n - q - r;
  in.sliding_poles = p.complex_vector("sliding_poles");
  if (in.sliding_poles.size() != k) {
    throw ParameterError(name, "sliding_poles",
                         std::to_string(in.sliding_poles.size()) +
                             " given, n - p - r = " + std::to_string(n) + " - " +
                             std::to_string(q) + " - " + std::to_string(r) + " = " +
                             std::to_string(k) + " needed (n states, p outputs, r invariant zeros" +
                             (r > 0 ? " " + format_complex_list(zeros, 6) : std::string()) +
                             ", which the sliding motion keeps)");
  }
  for (Eigen::Index i = 0; i < k; ++i) {
    if (!(in.sliding_poles(i).real() < 0.0)) {
      throw ParameterError(name, "sliding_poles",
                           format_complex(in.sliding_poles(i)) +
                               " is not stable: the sliding motion's poles must have Re < 0");
    }
  }
  return in;
}

SlidingModeEstimator::SlidingModeEstimator(SlidingModeEstimatorSpec spec,
                                           const EstimatorContext& context)
    : spec_(std::move(spec)),
      n_(context.model.A.rows()),
      m_(context.model.B.cols()),
      p_(context.C.rows()),
      k_(spec_.F.rows()),
      A_(context.model.A),
      B_(context.model.B),
      C_(context.C) {
  x_op_ = context.x_op.size() == n_ ? context.x_op : Eigen::VectorXd::Zero(n_);
  u_op_ = context.u_op.size() == m_ ? context.u_op : Eigen::VectorXd::Zero(m_);
  y_op_ = C_ * x_op_;
  if (spec_.fault_signals) {
    for (Eigen::Index i = 0; i < m_; ++i) {
      const std::string input = static_cast<std::size_t>(i) < context.model.input_names.size()
                                    ? context.model.input_names[static_cast<std::size_t>(i)]
                                    : "u" + std::to_string(i + 1);
      signal_names_.push_back("fault_" + input);
    }
  }
  x_check_ = Eigen::VectorXd::Zero(n_);
  x_bar_.resize(n_);
  x_hat_.resize(n_);
  du_.resize(m_);
  dy_.resize(p_);
  e_bar_.resize(p_);
  b_.resize(p_);
  e_ = Eigen::VectorXd::Zero(p_);
  tmp_p_.resize(p_);
  g_.resize(k_);
  gh_.resize(k_);
  omega_ = Eigen::VectorXd::Zero(k_);
  nu_ = Eigen::VectorXd::Zero(k_);
  fault_ = Eigen::VectorXd::Zero(m_);
  prepare(context.period);
}

void SlidingModeEstimator::prepare(double T) {
  if (!std::isfinite(T) || T <= 0.0) {
    throw InvalidArgument(spec_.name + ": the period T must be finite and > 0, got " +
                          format_number(T));
  }
  T_ = T;
  const linalg::SampledModel sampled = linalg::c2d(A_, B_, T);
  Phi_ = sampled.Phi;
  Gamma_ = sampled.Gamma;
  // In sliding, e1 = N (x̂ − x) evolves by N Φ R.
  reduced_radius_ = 0.0;
  if (spec_.N.rows() > 0) {
    const Eigen::MatrixXd reduced = spec_.N * Phi_ * spec_.R;
    reduced_radius_ = reduced.eigenvalues().cwiseAbs().maxCoeff();
    if (!(reduced_radius_ < 1.0)) {
      throw DesignError(DesignError::Stage::kEstimator,
                        spec_.name +
                            ": the sampled reduced-order error N e^{AT} R has spectral "
                            "radius " +
                            format_number(reduced_radius_) + " >= 1 at T = " + format_number(T) +
                            " s: the period is too long for the sliding motion (eig A11 = "
                            "invariant zeros and sliding_poles); shorten the control period");
    }
  }
  const Eigen::VectorXd Md =
      spec_.P2.array() * (1.0 - T * spec_.output_poles.array());  // P2 (I − T A22s) > 0.
  Minv_ = Md.cwiseInverse();
  FMinv_ = spec_.F * Minv_.asDiagonal();
  Ft_ = spec_.F.transpose();
  U_.resize(k_, k_);
  w_.resize(k_);
  if (k_ > 0) {
    const Eigen::MatrixXd W = FMinv_ * Ft_;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (W + W.transpose()));
    U_ = eig.eigenvectors();
    w_ = eig.eigenvalues();
    if (!(w_.minCoeff() > 0.0)) {
      throw DesignError(DesignError::Stage::kEstimator,
                        spec_.name + ": F M^-1 F' is singular (F has rank < " + std::to_string(k_) +
                            "): rank(C B) < m");
    }
    bound_ = 64 + static_cast<int>(std::ceil(std::log2(w_.maxCoeff() / w_.minCoeff())));
  }
  TSA_ = T * spec_.S * spec_.output_poles.asDiagonal();
  TJ_ = T * spec_.J;
  c_ = T * spec_.rho * spec_.scale;
  if (spec_.fault_signals) {
    const Eigen::MatrixXd CGamma = C_ * Gamma_;
    const Eigen::Index rank = linalg::rank(CGamma);
    if (rank < m_) {
      throw DesignError(DesignError::Stage::kEstimator,
                        spec_.name + ": rank(C Gamma) = " + std::to_string(rank) +
                            " < m = " + std::to_string(m_) + " at T = " + format_number(T) +
                            " s: the sampled fault map is singular; shorten the control period");
    }
    fault_map_ = T * linalg::pinv(CGamma) * C_ * spec_.J;
  }
}

CodeModel SlidingModeEstimator::code_model() const {
  return CodeModel::refused(spec_.name, "the " + spec_.name +
                                            " estimator is not generated yet: generate "
                                            "luenberger or kalman");
}

std::string SlidingModeEstimator::describe() const {
  std::string s = spec_.name + ": " + spec_.summary + ", output poles [";
  for (Eigen::Index i = 0; i < p_; ++i) {
    s += (i ? ", " : "") + format_number(spec_.output_poles(i), 4);
  }
  return s + "], rho " + format_number(spec_.rho) +
         ", implicit injection at T = " + format_number(T_) + " s";
}

void SlidingModeEstimator::reset(const Eigen::Ref<const Eigen::VectorXd>& x0) {
  x_check_ = x0 - x_op_;
  x_hat_ = x_check_;
  e_.setZero();
  omega_.setZero();
  nu_.setZero();
  fault_.setZero();
  iterations_ = 0;
}

void SlidingModeEstimator::sample(const Eigen::Ref<const Eigen::VectorXd>& y, bool fresh,
                                  const Eigen::Ref<const Eigen::VectorXd>& u, double Ts,
                                  Eigen::Ref<Eigen::VectorXd> x_hat,
                                  Eigen::Ref<Eigen::VectorXd> signals) {
  // A period other than the design's re-prepares the matrices (allocates; the simulator
  // always passes the control period the estimator was built for).
  if (std::abs(Ts - T_) > 1e-12 * T_) prepare(Ts);
  du_ = u - u_op_;
  x_bar_.noalias() = Phi_ * x_check_;
  x_bar_.noalias() += Gamma_ * du_;
  iterations_ = 0;
  if (!fresh) {
    // Between sensor samples: the model alone; the fault estimate is held.
    x_hat_ = x_bar_;
    x_check_ = x_bar_;
  } else {
    dy_ = y - y_op_;
    e_bar_.noalias() = C_ * x_bar_;
    e_bar_ -= dy_;
    b_ = spec_.P2.cwiseProduct(e_bar_);
    omega_.setZero();
    if (k_ > 0 && c_ > 0.0) {
      g_.noalias() = FMinv_ * b_;
      gh_.noalias() = U_.transpose() * g_;
      double t2 = 0.0;
      for (Eigen::Index i = 0; i < k_; ++i) t2 += (gh_(i) / w_(i)) * (gh_(i) / w_(i));
      if (std::sqrt(t2) <= c_) {
        // On the surface F e = 0: ω = W⁻¹ g / c, inside the unit ball.
        for (Eigen::Index i = 0; i < k_; ++i) gh_(i) /= w_(i) * c_;
      } else {
        // Off it: ω = U (ĝ_i / (r + c w_i)) with r = ‖F e‖ the root of the decreasing, convex
        // Σ ĝ_i² / (r + c w_i)² = 1 in [max(0, ‖ĝ‖ − c wmax), ‖ĝ‖ − c wmin].
        const double norm = gh_.norm();
        double lo = std::max(0.0, norm - c_ * w_.maxCoeff()), hi = norm - c_ * w_.minCoeff();
        const double eps = std::numeric_limits<double>::epsilon();
        double r = 0.5 * (lo + hi);
        while (iterations_ < bound_) {
          ++iterations_;
          double f = -1.0, df = 0.0;
          for (Eigen::Index i = 0; i < k_; ++i) {
            const double d = r + c_ * w_(i);
            const double q = gh_(i) * gh_(i) / (d * d);
            f += q;
            df -= 2.0 * q / d;
          }
          if (f == 0.0) break;
          (f > 0.0 ? lo : hi) = r;
          if (hi - lo <= 4.0 * eps * hi) break;
          const double newton = r - f / df;
          const double next = newton > lo && newton < hi ? newton : 0.5 * (lo + hi);
          const bool converged = std::abs(next - r) <= 2.0 * eps * r;
          r = next;
          if (converged) break;
        }
        for (Eigen::Index i = 0; i < k_; ++i) gh_(i) /= r + c_ * w_(i);
      }
      omega_.noalias() = U_ * gh_;
    }
    // e = M⁻¹ (b − c Fᵀ ω), ν = −ρ ω.
    tmp_p_.noalias() = Ft_ * omega_;
    e_ = Minv_.cwiseProduct(b_ - c_ * tmp_p_);
    nu_ = -spec_.rho * omega_;
    x_hat_ = x_bar_;
    x_hat_.noalias() += TSA_ * e_;
    x_hat_.noalias() += TJ_ * nu_;
    x_check_ = x_hat_;
    x_check_.noalias() -= spec_.S * e_;
    if (spec_.fault_signals) fault_.noalias() = fault_map_ * nu_;
  }
  x_hat = x_hat_ + x_op_;
  if (spec_.fault_signals) signals = fault_;
}

}  // namespace smc::detail
