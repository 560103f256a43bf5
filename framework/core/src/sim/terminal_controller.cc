// The controller of a terminal or nonsingular terminal surface (terminal_surface.h).

#include <smc/base/error.h>
#include <smc/core/terminal_controller.h>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>

#include "sim/controller_detail.h"
#include "sim/small_product.h"

namespace smc {

namespace {

constexpr double kPositionFloor = 1e-12;  // |e| in the terminal surface's |e|^(q/p − 1).

double sig(double z, double a) {
  return std::copysign(std::pow(std::abs(z), a), z);
}

class TerminalController final : public Controller {
 public:
  TerminalController(SlidingModeGains g, const LinearModel& model, const TerminalSurface& surface,
                     const Eigen::MatrixXd& Phi, std::unique_ptr<ReachingLaw> law,
                     std::unique_ptr<Smoothing> smoothing)
      : H_(surface.H),
        HA_(surface.H * model.A),
        HA2_(HA_ * model.A),
        Dinv_((HA_ * model.B).inverse()),
        Yinv_(g.G * model.B * Dinv_),
        W_(std::move(g.W)),
        Phi_(Phi),
        X_ss_(std::move(g.X_ss)),
        U_ss_(g.F),
        beta_(surface.beta),
        x_op_(std::move(g.x_op)),
        u_op_(std::move(g.u_op)),
        r_op_(std::move(g.r_op)),
        law_(std::move(law)),
        smoothing_(std::move(smoothing)),
        terminal_(surface.kind == TerminalKind::kTerminal),
        a_(surface.exponent()),
        ratio_(static_cast<double>(surface.q) / surface.p),
        formula_(surface.formula()),
        n_(H_.cols()),
        m_(H_.rows()),
        p_(g.F.cols()),
        xi_(n_),
        xs_(n_),
        rt_(p_),
        e_(m_),
        v_(m_),
        st_(m_),
        b_(m_),
        w_(m_),
        psi_(m_) {
    if (p_ > 0) U_ss_ += g.L * X_ss_;  // U_ss = F + L X_ss
  }

  Eigen::Index num_states() const override { return n_; }
  Eigen::Index num_inputs() const override { return m_; }
  Eigen::Index num_commands() const override { return p_; }
  Eigen::Index num_sliding() const override { return m_; }
  std::string describe() const override {
    return law_->name() + " reaching law, " + smoothing_->name() + " smoothing, on the " +
           (terminal_ ? "terminal" : "nonsingular terminal") + " surface " + formula_;
  }

  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double Ts, Eigen::Ref<Eigen::VectorXd> u,
              Eigen::Ref<Eigen::VectorXd> s) override {
    xi_ = x;  // ξ = x̃ − X_ss r̃
    if (x_op_.size() > 0) xi_ -= x_op_;
    if (p_ > 0) {
      rt_ = r;
      if (r_op_.size() > 0) rt_ -= r_op_;
      detail::multiply(X_ss_, rt_.data(), xs_.data());
      xi_ -= xs_;
    }
    detail::multiply(H_, xi_.data(), e_.data());
    detail::multiply(HA_, xi_.data(), v_.data());
    detail::multiply(HA2_, xi_.data(), b_.data());  // b = H A² ξ
    for (Eigen::Index i = 0; i < m_; ++i) {
      double kappa;
      if (terminal_) {
        st_(i) = v_(i) + beta_(i) * sig(e_(i), a_);
        kappa =
            beta_(i) * a_ * std::pow(std::max(std::abs(e_(i)), kPositionFloor), a_ - 1.0) * v_(i);
      } else {
        st_(i) = beta_(i) * e_(i) + sig(v_(i), a_);  // β times Feng et al.'s s
        // Within one period the term may bring v to zero, not past it: sig(v)^(2 − p/q) has
        // an infinite slope at v = 0, which the held sample would turn into a limit cycle.
        kappa = std::copysign(
            std::min(beta_(i) * ratio_ * std::pow(std::abs(v_(i)), 2.0 - a_), std::abs(v_(i)) / Ts),
            v_(i));
      }
      b_(i) = -b_(i) - kappa;
    }
    detail::multiply(Yinv_, st_.data(), s.data());  // σ = Y⁻¹ s_T, in the scale of G
    detail::multiply(Dinv_, b_.data(), u.data());   // D⁻¹ (−H A² ξ − κ)
    detail::multiply(Phi_, s.data(), w_.data());
    law_->psi(s, *smoothing_, psi_view_);
    w_ += psi_;
    detail::multiply(W_, w_.data(), u.data(), true);  // + W (Φ σ + ψ(σ))
    if (p_ > 0) detail::multiply(U_ss_, rt_.data(), u.data(), true);
    if (u_op_.size() > 0) u += u_op_;
    law_->advance(s, *smoothing_, Ts);
  }

  void reset() override { law_->reset(); }
  CodeModel code_model() const override {
    return CodeModel::refused("terminal",
                              "terminal surfaces ([surface] designer = \"terminal\" or "
                              "\"nonsingular_terminal\") are not generated yet: generate a "
                              "linear surface (lqr, pole_placement, eigenstructure, "
                              "output_feedback)");
  }

 private:
  Eigen::MatrixXd H_, HA_, HA2_, Dinv_, Yinv_, W_, Phi_, X_ss_, U_ss_;
  Eigen::VectorXd beta_, x_op_, u_op_, r_op_;
  std::unique_ptr<ReachingLaw> law_;
  std::unique_ptr<Smoothing> smoothing_;
  bool terminal_;
  double a_;      // The surface's exponent: q/p (terminal) or p/q (nonsingular).
  double ratio_;  // q/p.
  std::string formula_;
  Eigen::Index n_, m_, p_;
  Eigen::VectorXd xi_, xs_, rt_, e_, v_, st_, b_, w_;
  Eigen::VectorXd psi_;
  Eigen::Ref<Eigen::VectorXd> psi_view_{psi_};
};

void check_surface(const TerminalSurface& surface, const LinearModel& model) {
  const Eigen::Index m = model.num_inputs(), n = model.num_states();
  detail::check_gain(surface.H, m, n, "H (positions)");
  if (surface.beta.size() != m || !surface.beta.allFinite() || !(surface.beta.array() > 0).all()) {
    throw InvalidArgument("terminal surface: beta must have " + std::to_string(m) +
                          " finite positive entries");
  }
  const double a = surface.exponent();
  const bool in_range =
      surface.p > 0 && surface.q > 0 &&
      (surface.kind == TerminalKind::kTerminal ? a > 0.5 && a <= 1.0 : a >= 1.0 && a < 2.0);
  if (!in_range) {
    throw InvalidArgument("terminal surface: p = " + std::to_string(surface.p) +
                          ", q = " + std::to_string(surface.q) + " out of range");
  }
  const Eigen::MatrixXd HB = surface.H * model.B;
  const Eigen::MatrixXd D = surface.H * model.A * model.B;
  const double scale = std::max(1.0, model.B.cwiseAbs().maxCoeff());
  if (HB.cwiseAbs().maxCoeff() > 1e-12 * scale) {
    throw InvalidArgument("terminal surface: the positions are actuated directly (H B != 0)");
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(D);
  if (!lu.isInvertible()) {
    throw InvalidArgument(
        "terminal surface: H A B is singular (a position of relative degree "
        "above two)");
  }
}

}  // namespace

std::unique_ptr<Controller> make_terminal_controller(SlidingModeGains g, const LinearModel& model,
                                                     const TerminalSurface& surface,
                                                     const Eigen::MatrixXd& Phi,
                                                     std::unique_ptr<ReachingLaw> law,
                                                     std::unique_ptr<Smoothing> smoothing) {
  if (!law || !smoothing) throw InvalidArgument("terminal: missing reaching law or smoothing");
  const Eigen::Index m = model.num_inputs(), n = model.num_states(), p = g.F.cols();
  detail::check_gain(g.L, m, n, "L");
  detail::check_gain(g.G, m, n, "G");
  detail::check_gain(g.W, m, m, "W = (G B)^-1");
  detail::check_gain(g.F, m, p, "F");
  if (p > 0) detail::check_gain(g.X_ss, n, p, "X_ss");
  detail::check_gain(Phi, m, m, "Phi");
  detail::check_gain(model.A, n, n, "A");
  detail::check_offset(g.x_op, n, "x_op");
  detail::check_offset(g.u_op, m, "u_op");
  detail::check_offset(g.r_op, p, "r_op");
  check_surface(surface, model);
  // σ̇ = Φ σ + ψ needs W = (G B)⁻¹ of this model.
  const Eigen::MatrixXd WGB = g.W * g.G * model.B;
  if ((WGB - Eigen::MatrixXd::Identity(m, m)).cwiseAbs().maxCoeff() > 1e-8) {
    throw InvalidArgument(
        "terminal: W is not (G B)^-1 of this model (W G B - I up to " +
        format_number((WGB - Eigen::MatrixXd::Identity(m, m)).cwiseAbs().maxCoeff()) +
        "): the gains are of another model");
  }
  if (law->size() != m) {
    throw InvalidArgument("terminal: the reaching law has " + std::to_string(law->size()) +
                          " channels for " + std::to_string(m) + " sliding variables");
  }
  g.x_op = detail::nonzero_or_empty(g.x_op);
  g.u_op = detail::nonzero_or_empty(g.u_op);
  g.r_op = detail::nonzero_or_empty(g.r_op);
  return std::make_unique<TerminalController>(std::move(g), model, surface, Phi, std::move(law),
                                              std::move(smoothing));
}

}  // namespace smc
