// Integral sliding mode: σ = G (x̃ − x̃(0) − ∫ (A x̃ + B u_0) dt), zero from the first sample.

#include <smc/base/error.h>
#include <smc/core/integral_sliding.h>
#include <string>

#include "sim/controller_detail.h"
#include "sim/small_product.h"

namespace smc {

namespace {

class IntegralSlidingController final : public Controller {
 public:
  IntegralSlidingController(SlidingModeGains g, const LinearModel& model,
                            std::unique_ptr<ReachingLaw> law, std::unique_ptr<Smoothing> smoothing)
      : L_(std::move(g.L)),
        F_(std::move(g.F)),
        G_(std::move(g.G)),
        W_(std::move(g.W)),
        A_(model.A),
        B_(model.B),
        x_op_(std::move(g.x_op)),
        u_op_(std::move(g.u_op)),
        r_op_(std::move(g.r_op)),
        law_(std::move(law)),
        smoothing_(std::move(smoothing)),
        n_(G_.cols()),
        m_(L_.rows()),
        p_(F_.cols()),
        xt_(n_),
        rt_(p_),
        x0_(n_),
        x_prev_(n_),
        z_(n_),
        e_(n_),
        u0_(m_),
        u0_prev_(m_),
        wpsi_(m_),
        psi_(G_.rows()) {}

  Eigen::Index num_states() const override { return n_; }
  Eigen::Index num_inputs() const override { return m_; }
  Eigen::Index num_commands() const override { return p_; }
  Eigen::Index num_sliding() const override { return G_.rows(); }
  std::string describe() const override {
    return law_->name() + " reaching law, " + smoothing_->name() +
           " smoothing, on an integral sliding surface (no reaching phase)";
  }

  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double Ts, Eigen::Ref<Eigen::VectorXd> u,
              Eigen::Ref<Eigen::VectorXd> s) override {
    xt_ = x;  // x̃ = x − x_op, r̃ = r − r_op
    if (x_op_.size() > 0) xt_ -= x_op_;
    detail::multiply(L_, xt_.data(), u0_.data());  // u_0 = L x̃ + F r̃
    if (p_ > 0) {
      rt_ = r;
      if (r_op_.size() > 0) rt_ -= r_op_;
      detail::multiply(F_, rt_.data(), u0_.data(), true);
    }
    if (!started_) {
      x0_ = xt_;
      z_.setZero();
      started_ = true;
    } else {
      // z += ∫ over the sample just ended: A x̃ by the trapezoid, B u_0 exactly (it was held).
      e_ = x_prev_ + xt_;
      e_ *= 0.5 * h_prev_;
      detail::multiply(A_, e_.data(), z_.data(), true);
      wpsi_ = u0_prev_ * h_prev_;
      detail::multiply(B_, wpsi_.data(), z_.data(), true);
    }
    e_ = xt_ - x0_ - z_;
    detail::multiply(G_, e_.data(), s.data());  // σ
    law_->psi(s, *smoothing_, psi_view_);
    detail::multiply(W_, psi_.data(), wpsi_.data());
    for (Eigen::Index j = 0; j < m_; ++j) u(j) = u0_(j) + wpsi_(j);
    if (u_op_.size() > 0) u += u_op_;
    law_->advance(s, *smoothing_, Ts);
    x_prev_ = xt_;
    u0_prev_ = u0_;
    h_prev_ = Ts;
  }

  void reset() override {
    started_ = false;
    law_->reset();
  }

  // x̃(0) is taken at the first sample; the integral z then runs at the control period.
  CodeModel code_model() const override {
    CodeModel model;
    model.kind = "integral_sliding";
    model.add("L", L_).add("F", F_).add("G", G_).add("W", W_).add("A", A_).add("B", B_);
    model.add("x_op", x_op_.size() > 0 ? x_op_ : Eigen::VectorXd::Zero(n_));
    model.add("u_op", u_op_.size() > 0 ? u_op_ : Eigen::VectorXd::Zero(m_));
    model.add("r_op", r_op_.size() > 0 ? r_op_ : Eigen::VectorXd::Zero(p_));
    model.parts = {law_->code_model(), smc::code_model(*smoothing_)};
    return model;
  }

 private:
  Eigen::MatrixXd L_, F_, G_, W_, A_, B_;
  Eigen::VectorXd x_op_, u_op_, r_op_;
  std::unique_ptr<ReachingLaw> law_;
  std::unique_ptr<Smoothing> smoothing_;
  Eigen::Index n_, m_, p_;
  Eigen::VectorXd xt_, rt_, x0_, x_prev_, z_, e_, u0_, u0_prev_, wpsi_;
  Eigen::VectorXd psi_;
  Eigen::Ref<Eigen::VectorXd> psi_view_{psi_};
  bool started_ = false;  // x̃(0) taken
  double h_prev_ = 0.0;   // The period of the sample just ended.
};

}  // namespace

std::unique_ptr<Controller> make_integral_sliding_controller(SlidingModeGains g,
                                                             const LinearModel& model,
                                                             std::unique_ptr<ReachingLaw> law,
                                                             std::unique_ptr<Smoothing> smoothing) {
  if (!law || !smoothing) {
    throw InvalidArgument("integral sliding: missing reaching law or smoothing");
  }
  const Eigen::Index m = g.G.rows(), n = g.G.cols(), p = g.F.cols();
  detail::check_gain(g.G, m, n, "G");
  detail::check_gain(g.L, m, n, "L");
  detail::check_gain(g.F, m, p, "F");
  detail::check_gain(g.W, m, m, "W = (G B)^-1");
  detail::check_gain(model.A, n, n, "A");
  detail::check_gain(model.B, n, m, "B");
  detail::check_offset(g.x_op, n, "x_op");
  detail::check_offset(g.u_op, m, "u_op");
  detail::check_offset(g.r_op, p, "r_op");
  if (law->size() != m) {
    throw InvalidArgument("integral sliding: the reaching law has " + std::to_string(law->size()) +
                          " channels for " + std::to_string(m) + " sliding variables");
  }
  g.x_op = detail::nonzero_or_empty(g.x_op);
  g.u_op = detail::nonzero_or_empty(g.u_op);
  g.r_op = detail::nonzero_or_empty(g.r_op);
  return std::make_unique<IntegralSlidingController>(std::move(g), model, std::move(law),
                                                     std::move(smoothing));
}

}  // namespace smc
