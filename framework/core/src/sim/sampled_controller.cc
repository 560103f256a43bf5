// Sliding modes on the sampled nominal model: explicit (Gao) and implicit (Acary-Brogliato)
// steps of the reaching law, with the disturbance predicted from the last sample.

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/sampled_controller.h>
#include <smc/core/simulation.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sim/controller_detail.h"

namespace smc {

const char* to_string(Discretization d) {
  switch (d) {
    case Discretization::kEmulated:
      return "emulated";
    case Discretization::kExplicit:
      return "explicit";
    case Discretization::kImplicit:
      return "implicit";
  }
  return "emulated";
}

std::optional<Discretization> discretization_named(const std::string& name) {
  for (const Discretization d :
       {Discretization::kEmulated, Discretization::kExplicit, Discretization::kImplicit}) {
    if (name == to_string(d)) return d;
  }
  return std::nullopt;
}

namespace {

class SampledController final : public Controller {
 public:
  SampledController(SlidingModeGains g, const linalg::SampledModel& model,
                    std::unique_ptr<ReachingLaw> law, std::unique_ptr<Smoothing> smoothing,
                    Discretization d, const SampledLawOptions& o)
      : G_(std::move(g.G)),
        GPhi_(G_ * model.Phi),
        Phi_(model.Phi),
        Gamma_(model.Gamma),
        Wd_((G_ * model.Gamma).inverse()),
        X_ss_(std::move(g.X_ss)),
        U_ss_(g.F),
        x_op_(std::move(g.x_op)),
        u_op_(std::move(g.u_op)),
        r_op_(std::move(g.r_op)),
        u_min_(o.u_min),
        u_max_(o.u_max),
        law_(std::move(law)),
        smoothing_(std::move(smoothing)),
        discretization_(d),
        T_(model.T),
        predict_(o.predict_disturbance),
        n_(G_.cols()),
        m_(G_.rows()),
        p_(g.F.cols()),
        e_(n_),
        e_previous_(n_),
        z_(n_),
        z_next_(n_),
        xs_(n_),
        rt_(p_),
        s_z_(m_),
        s_next_(m_),
        s_hat_(m_),
        w_hat_(m_),
        v_(m_),
        base_(m_),
        applied_previous_(m_),
        in_flight_(m_, o.delay) {
    if (p_ > 0) U_ss_ += g.L * X_ss_;  // The equilibrium input per unit command.
    if (discretization_ == Discretization::kImplicit) law_->prepare_implicit(T_);
  }

  Eigen::Index num_states() const override { return n_; }
  Eigen::Index num_inputs() const override { return m_; }
  Eigen::Index num_commands() const override { return p_; }
  Eigen::Index num_sliding() const override { return m_; }
  std::string describe() const override {
    return law_->name() + " reaching law, " + to_string(discretization_) +
           " on the sampled model (T = " + format_number(T_) + ")" +
           (discretization_ == Discretization::kExplicit ? ", " + smoothing_->name() + " smoothing"
                                                         : std::string()) +
           (in_flight_.cols() > 0
                ? ", predicting " + plural(in_flight_.cols(), "sample") + " of delay"
                : std::string()) +
           (predict_ ? ", disturbance predicted" : "");
  }

  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double /*Ts*/,
              Eigen::Ref<Eigen::VectorXd> u, Eigen::Ref<Eigen::VectorXd> s) override {
    deviation(x, r);
    s.noalias() = G_ * e_;
    const bool implicit = discretization_ == Discretization::kImplicit;
    // ŵ from the last sample's one-step prediction, after a sample within the limits (against
    // a saturated actuator the error is not the disturbance, and cancelling it would wind up).
    const bool predicted = predict_ && started_ && !limited_;
    if (predicted) {
      z_.noalias() = Phi_ * e_previous_;
      z_.noalias() += Gamma_ * applied_previous_;
      s_hat_.noalias() = G_ * z_;
      s_hat_ = s - s_hat_;
      w_hat_.noalias() = Wd_ * s_hat_;
    } else {
      w_hat_.setZero();
    }
    predict_ahead();
    // Used only while sliding, within reach of s = 0 in delay + 1 steps: in the reaching phase
    // the error also holds what the model misses far from the surface (an actuator's own
    // saturation, say).
    s_hat_ = s_z_ / static_cast<double>(in_flight_.cols() + 1);
    if (predicted && !law_->step_reaches_zero(s_hat_, *smoothing_, T_, implicit, s_next_)) {
      w_hat_.setZero();
      predict_ahead();
    }
    if (implicit) {
      law_->implicit_step(s_z_, T_, s_next_);
    } else {
      law_->explicit_step(s_z_, *smoothing_, T_, s_next_);
    }
    s_next_.noalias() -= GPhi_ * z_;
    v_.noalias() = Wd_ * s_next_;
    v_ -= w_hat_;
    limited_ = limit();
    for (Eigen::Index j = 0; j < m_; ++j) u(j) = base_(j) + v_(j);
    // What the plant receives over the coming period, for the next prediction.
    if (in_flight_.cols() > 0) {
      applied_previous_ = in_flight_.col(head_);
      in_flight_.col(head_) = v_;
      head_ = (head_ + 1) % in_flight_.cols();
    } else {
      applied_previous_ = v_;
    }
    e_previous_ = e_;
    started_ = true;
  }

  CodeModel code_model() const override {
    return CodeModel::refused(
        std::string("sampled ") + to_string(discretization_),
        std::string("the law on the sampled model ([reaching] discretization = \"") +
            to_string(discretization_) +
            "\") is not generated yet: generate discretization = \"emulated\"");
  }

  void reset() override {
    law_->reset();
    in_flight_.setZero();
    w_hat_.setZero();
    applied_previous_.setZero();
    head_ = 0;
    started_ = false;
    limited_ = false;
  }

 private:
  // z = e at the sample the new input first acts, from the inputs still in flight (and ŵ),
  // and s_z = G z.
  void predict_ahead() {
    z_ = e_;
    for (Eigen::Index j = 0; j < in_flight_.cols(); ++j) {
      v_ = in_flight_.col((head_ + j) % in_flight_.cols()) + w_hat_;
      z_next_.noalias() = Phi_ * z_;
      z_next_.noalias() += Gamma_ * v_;
      z_ = z_next_;
    }
    s_z_.noalias() = G_ * z_;
  }

  // e = x̃ − X_ss r̃ and the equilibrium input base = u_op + U_ss r̃.
  void deviation(const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& r) {
    e_ = x;
    if (x_op_.size() > 0) e_ -= x_op_;
    if (u_op_.size() > 0) {
      base_ = u_op_;
    } else {
      base_.setZero();
    }
    if (p_ == 0) return;
    rt_ = r;
    if (r_op_.size() > 0) rt_ -= r_op_;
    xs_.noalias() = X_ss_ * rt_;
    e_ -= xs_;
    base_.noalias() += U_ss_ * rt_;
  }

  // v scaled by the largest λ ∈ [0, 1] that keeps base + λ v within the limits, then the
  // per-channel clip the plant applies: v is what the plant receives beyond base. True when
  // that changed v.
  bool limit() {
    if (u_min_.size() == 0) return false;
    double lambda = 1.0;
    for (Eigen::Index j = 0; j < m_; ++j) {
      const double u = base_(j) + v_(j);
      if (u > u_max_(j) && v_(j) > 0.0) lambda = std::min(lambda, (u_max_(j) - base_(j)) / v_(j));
      if (u < u_min_(j) && v_(j) < 0.0) lambda = std::min(lambda, (u_min_(j) - base_(j)) / v_(j));
    }
    lambda = std::max(lambda, 0.0);
    bool changed = lambda < 1.0;
    for (Eigen::Index j = 0; j < m_; ++j) {
      const double u = std::clamp(base_(j) + lambda * v_(j), u_min_(j), u_max_(j));
      changed |= u != base_(j) + v_(j);
      v_(j) = u - base_(j);
    }
    return changed;
  }

  Eigen::MatrixXd G_, GPhi_, Phi_, Gamma_, Wd_, X_ss_, U_ss_;
  Eigen::VectorXd x_op_, u_op_, r_op_, u_min_, u_max_;
  std::unique_ptr<ReachingLaw> law_;
  std::unique_ptr<Smoothing> smoothing_;
  Discretization discretization_;
  double T_;
  bool predict_;
  Eigen::Index n_, m_, p_;
  Eigen::VectorXd e_, e_previous_, z_, z_next_, xs_, rt_, s_z_, s_next_, s_hat_, w_hat_, v_, base_,
      applied_previous_;
  Eigen::MatrixXd in_flight_;  // The inputs (beyond base) still to reach the plant, oldest first.
  Eigen::Index head_ = 0;
  bool started_ = false;
  bool limited_ = false;  // The last input was scaled or clipped into the limits.
};

void check_limits(const SampledLawOptions& o, Eigen::Index m) {
  if (o.u_min.size() == 0 && o.u_max.size() == 0) return;
  if (o.u_min.size() != m || o.u_max.size() != m) {
    throw InvalidArgument("sampled controller: the input limits must have " + plural(m, "entry") +
                          " each");
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    if (std::isnan(o.u_min(j)) || std::isnan(o.u_max(j)) || !(o.u_min(j) < o.u_max(j))) {
      throw InvalidArgument("sampled controller: input " + std::to_string(j + 1) + " has limits [" +
                            format_number(o.u_min(j)) + ", " + format_number(o.u_max(j)) +
                            "]: give min < max");
    }
  }
}

// The explicit step of the linear part, s[k+1] = (I + T Φ) s, must be a contraction.
void check_explicit(const ReachingLaw& law, double T) {
  const Eigen::Index m = law.size();
  const Eigen::MatrixXd step = Eigen::MatrixXd::Identity(m, m) + T * law.Phi();
  const double radius = step.eigenvalues().cwiseAbs().maxCoeff();
  if (!(radius < 1.0) && !law.Phi().isZero(0.0)) {
    throw ParameterError("reaching", "discretization",
                         "\"explicit\" steps the '" + law.name() +
                             "' law's linear part by I + T Phi, "
                             "whose spectral radius is " +
                             format_number(radius) + " >= 1 at T = " + format_number(T) +
                             ": the sampled loop would diverge; shorten "
                             "simulation.control_period, slow the law's rates (|T lambda| < 2), "
                             "or use discretization = \"implicit\"");
  }
}

}  // namespace

std::unique_ptr<Controller> make_sampled_controller(SlidingModeGains g,
                                                    const linalg::SampledModel& model,
                                                    std::unique_ptr<ReachingLaw> law,
                                                    std::unique_ptr<Smoothing> smoothing,
                                                    Discretization d, const SampledLawOptions& o) {
  if (!law || !smoothing) throw InvalidArgument("sampled controller: missing law or smoothing");
  if (d == Discretization::kEmulated) {
    throw InvalidArgument("sampled controller: an emulated law is make_sliding_mode_controller's");
  }
  const Eigen::Index n = g.G.cols(), m = g.G.rows(), p = g.F.cols();
  detail::check_gain(g.G, m, n, "G");
  detail::check_gain(g.L, m, n, "L");
  detail::check_gain(g.F, m, p, "F");
  if (p > 0) detail::check_gain(g.X_ss, n, p, "X_ss");
  detail::check_gain(model.Phi, n, n, "Phi (sampled)");
  detail::check_gain(model.Gamma, n, m, "Gamma (sampled)");
  detail::check_offset(g.x_op, n, "x_op");
  detail::check_offset(g.u_op, m, "u_op");
  detail::check_offset(g.r_op, p, "r_op");
  if (!(model.T > 0.0) || !std::isfinite(model.T)) {
    throw InvalidArgument("sampled controller: the sample period must be > 0 and finite");
  }
  if (law->size() != m) {
    throw InvalidArgument("sampled controller: the reaching law has " +
                          std::to_string(law->size()) + " channels for " + plural(m, "input"));
  }
  if (o.delay < 0 || o.delay > kMaxControlDelay) {
    throw InvalidArgument("sampled controller: delay must be in [0, " +
                          std::to_string(kMaxControlDelay) + "]");
  }
  check_limits(o, m);
  if (d == Discretization::kImplicit && !law->has_implicit_step()) {
    throw InvalidArgument("reaching law '" + law->name() + "' has no implicit discretization");
  }
  if (d == Discretization::kExplicit) check_explicit(*law, model.T);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(g.G * model.Gamma);
  const Eigen::VectorXd sv = svd.singularValues();
  if (!(sv(m - 1) > 1e-12 * sv(0))) {
    throw DesignError(
        "the surface G and the sampled input matrix Gamma give G Gamma with "
        "singular values " +
        format_complex_list(sv.cast<std::complex<double>>()) +
        ": the law cannot place s at the next sample; check that the surface's "
        "G B is invertible, or lengthen the control period");
  }
  return std::make_unique<SampledController>(std::move(g), model, std::move(law),
                                             std::move(smoothing), d, o);
}

}  // namespace smc
