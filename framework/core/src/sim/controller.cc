#include <smc/base/error.h>
#include <smc/core/controller.h>
#include <cmath>

#include "sim/controller_detail.h"
#include "sim/small_product.h"

namespace smc {

namespace {

Eigen::VectorXd full(const Eigen::VectorXd& v, Eigen::Index size) {
  return v.size() == 0 ? Eigen::VectorXd::Zero(size) : v;
}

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
        x_op_(detail::nonzero_or_empty(g_.x_op)),
        u_op_(detail::nonzero_or_empty(g_.u_op)),
        r_op_(detail::nonzero_or_empty(g_.r_op)),
        xt_(g_.L.cols()),
        rt_(g_.F.cols()),
        e_(g_.L.cols()),
        ne_(g_.L.rows()) {}

  Eigen::Index num_states() const override { return g_.L.cols(); }
  Eigen::Index num_inputs() const override { return g_.L.rows(); }
  Eigen::Index num_commands() const override { return g_.F.cols(); }
  Eigen::Index num_sliding() const override { return g_.M.rows(); }
  std::string describe() const override {
    return "fixed gains u = u_op + L x~ + F r~ + rho N e / |M e|, " + smoothing_->name() +
           " smoothing, nonlinear term on " +
           (on_ == NonlinearOn::kState ? "the state" : "the error");
  }

  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double /*Ts*/,
              Eigen::Ref<Eigen::VectorXd> u, Eigen::Ref<Eigen::VectorXd> s) override {
    const bool track = r.size() > 0;
    const double* xt = x.data();  // x̃ = x − x_op
    if (x_op_.size() > 0) {
      detail::subtract(x.data(), x_op_, xt_.data());
      xt = xt_.data();
    }
    const double* rt = r.data();  // r̃ = r − r_op
    if (track && r_op_.size() > 0) {
      detail::subtract(r.data(), r_op_, rt_.data());
      rt = rt_.data();
    }
    if (on_ == NonlinearOn::kError && track) {
      detail::multiply(X_ss_, rt, e_.data());  // e = x̃ − X_ss r̃
      for (Eigen::Index i = 0; i < e_.size(); ++i) e_(i) = xt[i] - e_(i);
    } else {
      for (Eigen::Index i = 0; i < e_.size(); ++i) e_(i) = xt[i];
    }
    detail::multiply(M_, e_.data(), s.data());
    detail::multiply(L_, xt, u.data());
    if (track) detail::multiply(F_, rt, u.data(), true);
    detail::multiply(N_, e_.data(), ne_.data());
    const double gain = g_.rho * smoothing_->unit_gain(s.norm());
    for (Eigen::Index i = 0; i < u.size(); ++i) u(i) += gain * ne_(i);
    if (u_op_.size() > 0) u += u_op_;
  }

  void reset() override {}

  CodeModel code_model() const override {
    CodeModel model;
    model.kind = "fixed_gains";
    model.add("on_error", on_ == NonlinearOn::kError ? 1.0 : 0.0);
    model.add("L", L_).add("M", M_).add("N", N_).add("F", F_).add("rho", g_.rho);
    model.add("X_ss", X_ss_.size() > 0 ? X_ss_ : Eigen::MatrixXd::Zero(L_.cols(), F_.cols()));
    model.add("x_op", full(g_.x_op, L_.cols())).add("u_op", full(g_.u_op, L_.rows()));
    model.add("r_op", full(g_.r_op, F_.cols()));
    model.parts = {smc::code_model(*smoothing_)};
    return model;
  }

 private:
  FixedGains g_;
  std::unique_ptr<Smoothing> smoothing_;
  NonlinearOn on_;
  Eigen::MatrixXd L_, M_, N_, F_, X_ss_;  // The gains, for sample().
  Eigen::VectorXd x_op_, u_op_, r_op_;    // Empty when zero.
  Eigen::VectorXd xt_, rt_;               // x̃, r̃.
  Eigen::VectorXd e_;
  Eigen::VectorXd ne_;  // N e.
};

}  // namespace

std::unique_ptr<Controller> make_fixed_gain_controller(FixedGains gains,
                                                       std::unique_ptr<Smoothing> smoothing,
                                                       NonlinearOn on) {
  if (!smoothing) throw InvalidArgument("controller: missing smoothing");
  const Eigen::Index m = gains.L.rows();
  const Eigen::Index n = gains.L.cols();
  detail::check_gain(gains.L, m, n, "L");
  detail::check_gain(gains.M, gains.M.rows(), n, "M");
  detail::check_gain(gains.N, m, n, "N");
  detail::check_gain(gains.F, m, gains.F.cols(), "F");
  if (on == NonlinearOn::kError && gains.F.cols() > 0) {
    detail::check_gain(gains.X_ss, n, gains.F.cols(), "X_ss");
  }
  detail::check_offset(gains.x_op, n, "x_op");
  detail::check_offset(gains.u_op, m, "u_op");
  detail::check_offset(gains.r_op, gains.F.cols(), "r_op");
  if (!std::isfinite(gains.rho) || gains.rho < 0.0) {
    throw InvalidArgument("controller: rho must be >= 0 and finite");
  }
  return std::make_unique<FixedGainController>(std::move(gains), std::move(smoothing), on);
}

}  // namespace smc
