#include <smc/base/error.h>
#include <smc/core/controller.h>
#include <cmath>

#include "sim/small_product.h"

namespace smc {

namespace {

void check(const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols, const char* name) {
  if (M.rows() != rows || M.cols() != cols) {
    throw InvalidArgument(std::string("controller: ") + name + " must be " + std::to_string(rows) +
                          "x" + std::to_string(cols) + ", got " + std::to_string(M.rows()) + "x" +
                          std::to_string(M.cols()));
  }
  if (!M.allFinite()) {
    throw InvalidArgument(std::string("controller: ") + name + " has non-finite entries");
  }
}

class SlidingModeController final : public Controller {
 public:
  SlidingModeController(SlidingModeGains g, std::unique_ptr<ReachingLaw> law,
                        std::unique_ptr<Smoothing> smoothing, NonlinearOn on)
      : g_(std::move(g)),
        law_(std::move(law)),
        smoothing_(std::move(smoothing)),
        on_(on),
        L_(g_.L),
        F_(g_.F),
        G_(g_.G),
        W_(g_.W),
        X_ss_(g_.X_ss),
        e_(g_.G.cols()),
        psi_(g_.G.rows()),
        psi_view_(psi_) {}

  Eigen::Index num_states() const override { return g_.G.cols(); }
  Eigen::Index num_inputs() const override { return g_.L.rows(); }
  Eigen::Index num_commands() const override { return g_.F.cols(); }
  Eigen::Index num_sliding() const override { return g_.G.rows(); }
  std::string describe() const override {
    return law_->name() + " reaching law, " + smoothing_->name() +
           " smoothing, nonlinear term on " +
           (on_ == NonlinearOn::kState ? "the state" : "the error");
  }

  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double Ts, Eigen::Ref<Eigen::VectorXd> u,
              Eigen::Ref<Eigen::VectorXd> s) override {
    const bool track = r.size() > 0;
    if (on_ == NonlinearOn::kError && track) {
      detail::multiply(X_ss_, r.data(), e_.data());  // e = x − X_ss r
      for (Eigen::Index i = 0; i < e_.size(); ++i) e_(i) = x(i) - e_(i);
      detail::multiply(G_, e_.data(), s.data());
    } else {
      detail::multiply(G_, x.data(), s.data());
    }
    law_->psi(s, *smoothing_, psi_view_);
    detail::multiply(L_, x.data(), u.data());
    if (track) detail::multiply(F_, r.data(), u.data(), true);
    detail::multiply(W_, psi_.data(), u.data(), true);
    law_->advance(s, *smoothing_, Ts);
  }

  void reset() override { law_->reset(); }

 private:
  SlidingModeGains g_;
  std::unique_ptr<ReachingLaw> law_;
  std::unique_ptr<Smoothing> smoothing_;
  NonlinearOn on_;
  detail::RowMatrix L_, F_, G_, W_, X_ss_;  // Row-major copies of the gains, for sample().
  Eigen::VectorXd e_;
  Eigen::VectorXd psi_;
  Eigen::Ref<Eigen::VectorXd> psi_view_;  // Bound once: a Ref built per call stalls the callee.
};

class FixedGainController final : public Controller {
 public:
  FixedGainController(FixedGains g, std::unique_ptr<Smoothing> smoothing, NonlinearOn on)
      : g_(std::move(g)),
        smoothing_(std::move(smoothing)),
        on_(on),
        L_(g_.L),
        M_(g_.M),
        N_(g_.N),
        F_(g_.F),
        X_ss_(g_.X_ss),
        e_(g_.L.cols()),
        ne_(g_.L.rows()) {}

  Eigen::Index num_states() const override { return g_.L.cols(); }
  Eigen::Index num_inputs() const override { return g_.L.rows(); }
  Eigen::Index num_commands() const override { return g_.F.cols(); }
  Eigen::Index num_sliding() const override { return g_.M.rows(); }
  std::string describe() const override {
    return "fixed gains u = L x + F r + rho N e / |M e|, " + smoothing_->name() +
           " smoothing, nonlinear term on " +
           (on_ == NonlinearOn::kState ? "the state" : "the error");
  }

  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double /*Ts*/,
              Eigen::Ref<Eigen::VectorXd> u, Eigen::Ref<Eigen::VectorXd> s) override {
    const bool track = r.size() > 0;
    if (on_ == NonlinearOn::kError && track) {
      detail::multiply(X_ss_, r.data(), e_.data());  // e = x − X_ss r
      for (Eigen::Index i = 0; i < e_.size(); ++i) e_(i) = x(i) - e_(i);
    } else {
      e_ = x;
    }
    detail::multiply(M_, e_.data(), s.data());
    detail::multiply(L_, x.data(), u.data());
    if (track) detail::multiply(F_, r.data(), u.data(), true);
    detail::multiply(N_, e_.data(), ne_.data());
    const double gain = g_.rho * smoothing_->unit_gain(s.norm());
    for (Eigen::Index i = 0; i < u.size(); ++i) u(i) += gain * ne_(i);
  }

  void reset() override {}

 private:
  FixedGains g_;
  std::unique_ptr<Smoothing> smoothing_;
  NonlinearOn on_;
  detail::RowMatrix L_, M_, N_, F_, X_ss_;  // Row-major copies of the gains, for sample().
  Eigen::VectorXd e_;
  Eigen::VectorXd ne_;  // N e.
};

}  // namespace

std::unique_ptr<Controller> make_sliding_mode_controller(SlidingModeGains gains,
                                                         std::unique_ptr<ReachingLaw> law,
                                                         std::unique_ptr<Smoothing> smoothing,
                                                         NonlinearOn on) {
  if (!law || !smoothing) throw InvalidArgument("controller: missing reaching law or smoothing");
  const Eigen::Index m = gains.G.rows();
  const Eigen::Index n = gains.G.cols();
  const Eigen::Index p = gains.F.cols();
  check(gains.G, m, n, "G");
  check(gains.L, m, n, "L");
  check(gains.F, m, p, "F");
  check(gains.W, m, m, "W = (G B)^-1");
  if (on == NonlinearOn::kError && p > 0) check(gains.X_ss, n, p, "X_ss");
  if (law->size() != m) {
    throw InvalidArgument("controller: the reaching law has " + std::to_string(law->size()) +
                          " channels for " + std::to_string(m) + " sliding variables");
  }
  return std::make_unique<SlidingModeController>(std::move(gains), std::move(law),
                                                 std::move(smoothing), on);
}

std::unique_ptr<Controller> make_fixed_gain_controller(FixedGains gains,
                                                       std::unique_ptr<Smoothing> smoothing,
                                                       NonlinearOn on) {
  if (!smoothing) throw InvalidArgument("controller: missing smoothing");
  const Eigen::Index m = gains.L.rows();
  const Eigen::Index n = gains.L.cols();
  check(gains.L, m, n, "L");
  check(gains.M, gains.M.rows(), n, "M");
  check(gains.N, m, n, "N");
  check(gains.F, m, gains.F.cols(), "F");
  if (on == NonlinearOn::kError && gains.F.cols() > 0) {
    check(gains.X_ss, n, gains.F.cols(), "X_ss");
  }
  if (!std::isfinite(gains.rho) || gains.rho < 0.0) {
    throw InvalidArgument("controller: rho must be >= 0 and finite");
  }
  return std::make_unique<FixedGainController>(std::move(gains), std::move(smoothing), on);
}

}  // namespace smc
