// Integral action in flight: the integral of the tracking error, a state of the controller.

#include <smc/base/error.h>
#include <smc/core/integral_action.h>
#include <smc/linalg/pinv.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace smc {

namespace {

class IntegralActionController final : public Controller {
 public:
  IntegralActionController(const Eigen::MatrixXd& H, std::unique_ptr<Controller> inner,
                           Eigen::VectorXd u_min, Eigen::VectorXd u_max, Eigen::MatrixXd L_r)
      : H_(H),
        L_r_(std::move(L_r)),
        inner_(std::move(inner)),
        p_(H.rows()),
        n_(H.cols()),
        xa_(Eigen::VectorXd::Zero(p_ + n_)),
        step_(Eigen::VectorXd::Zero(p_)),
        u_min_(std::move(u_min)),
        u_max_(std::move(u_max)) {}

  Eigen::Index num_states() const override { return n_; }
  Eigen::Index num_inputs() const override { return inner_->num_inputs(); }
  Eigen::Index num_commands() const override { return p_; }
  Eigen::Index num_sliding() const override { return inner_->num_sliding(); }
  std::string describe() const override {
    return inner_->describe() + ", with integral action on " +
           (p_ == 1 ? std::string("the tracked output") : std::to_string(p_) + " tracked outputs");
  }

  // A tracked output H_i x that the sensors measure, H_i = K_i C exactly (to 1e-12), is
  // integrated from the reading, K_i y, instead of from the estimate.
  void bind_sensors(const Eigen::MatrixXd& C) override {
    read_.clear();  // Full-state feedback (an empty C): every output from x.
    if (C.size() == 0) return;
    const Eigen::MatrixXd K = H_ * linalg::pinv(C);
    K_ = Eigen::MatrixXd::Zero(p_, C.rows());
    read_.assign(static_cast<std::size_t>(p_), false);
    for (Eigen::Index i = 0; i < p_; ++i) {
      const double gap = (K.row(i) * C - H_.row(i)).norm();
      if (gap <= 1e-12 * std::max(1.0, H_.row(i).norm())) {
        K_.row(i) = K.row(i);
        read_[static_cast<std::size_t>(i)] = true;
      }
    }
    y_ = Eigen::VectorXd::Zero(C.rows());
  }
  void sensed(const Eigen::Ref<const Eigen::VectorXd>& y) override { y_ = y; }

  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double Ts, Eigen::Ref<Eigen::VectorXd> u,
              Eigen::Ref<Eigen::VectorXd> s) override {
    xa_.tail(n_) = x;  // xa_ = [x_r; x]; x_r is kept in its head.
    inner_->sample(xa_, r, Ts, u, s);
    for (Eigen::Index i = 0; i < p_; ++i) {
      const bool read = !read_.empty() && read_[static_cast<std::size_t>(i)];
      step_(i) = Ts * (r(i) - (read ? K_.row(i).dot(y_) : H_.row(i).dot(x)));
    }
    for (Eigen::Index j = 0; j < u.size(); ++j) {
      const bool above = u(j) > u_max_(j), below = u(j) < u_min_(j);
      if (!above && !below) continue;
      if (L_r_.size() == 0) return;  // Saturating, direction unknown: hold x_r.
      const double push = L_r_.row(j).dot(step_);
      if ((above && push > 0.0) || (below && push < 0.0)) return;  // Deeper: hold x_r.
    }
    xa_.head(p_) += step_;
  }

  void reset() override {
    xa_.setZero();
    inner_->reset();
  }

  // x_r from 0; "read" marks the tracked outputs integrated from the reading K_i y.
  CodeModel code_model() const override {
    CodeModel model;
    model.kind = "integral_action";
    model.add("H", H_).add("L_r", L_r_).add("u_min", u_min_).add("u_max", u_max_);
    Eigen::VectorXd read = Eigen::VectorXd::Zero(p_);
    for (std::size_t i = 0; i < read_.size(); ++i) {
      read(static_cast<Eigen::Index>(i)) = read_[i] ? 1.0 : 0.0;
    }
    model.add("read", read).add("K_read", K_);
    model.parts = {inner_->code_model()};
    return model;
  }

 private:
  Eigen::MatrixXd H_;
  Eigen::MatrixXd L_r_;  // ∂u/∂x_r of the linear part; empty: hold on any saturation.
  std::unique_ptr<Controller> inner_;
  Eigen::Index p_, n_;
  Eigen::VectorXd xa_;
  Eigen::VectorXd step_;           // This sample's Ts (r − H x).
  Eigen::MatrixXd K_;              // Output feedback: H_i = K_i C for the outputs read.
  std::vector<bool> read_;         // Per tracked output: integrated from the reading y.
  Eigen::VectorXd y_;              // The last reading.
  Eigen::VectorXd u_min_, u_max_;  // ±inf where an input has no limit.
};

Eigen::VectorXd limit_or(const std::vector<double>& given, Eigen::Index m, double none,
                         const char* which) {
  if (given.empty()) return Eigen::VectorXd::Constant(m, none);
  if (static_cast<Eigen::Index>(given.size()) != m) {
    throw InvalidArgument(std::string("integral action: ") + which + " limits must be empty or " +
                          std::to_string(m) + " (one per input), got " +
                          std::to_string(given.size()));
  }
  Eigen::VectorXd v(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    v(j) =
        std::isnan(given[static_cast<std::size_t>(j)]) ? none : given[static_cast<std::size_t>(j)];
  }
  return v;
}

}  // namespace

std::unique_ptr<Controller> make_integral_action_controller(const Eigen::MatrixXd& H,
                                                            std::unique_ptr<Controller> inner,
                                                            const InputLimits& limits,
                                                            const Eigen::MatrixXd& L_r) {
  if (!inner) throw InvalidArgument("integral action: no controller to wrap");
  if (H.rows() == 0 || !H.allFinite()) {
    throw InvalidArgument("integral action: H needs at least one finite row");
  }
  if (inner->num_states() != H.rows() + H.cols() || inner->num_commands() != H.rows()) {
    throw InvalidArgument(
        "integral action: the controller must take the " + std::to_string(H.rows()) +
        " integral states and the " + std::to_string(H.cols()) + " states of the plant (" +
        std::to_string(H.rows() + H.cols()) + ") and " + std::to_string(H.rows()) +
        " commands, got " + std::to_string(inner->num_states()) + " and " +
        std::to_string(inner->num_commands()));
  }
  const Eigen::Index m = inner->num_inputs();
  if (L_r.size() > 0 && (L_r.rows() != m || L_r.cols() != H.rows() || !L_r.allFinite())) {
    throw InvalidArgument("integral action: L_r must be a finite " + std::to_string(m) + "x" +
                          std::to_string(H.rows()) + " matrix (inputs x integrals), got " +
                          std::to_string(L_r.rows()) + "x" + std::to_string(L_r.cols()));
  }
  const double inf = std::numeric_limits<double>::infinity();
  return std::make_unique<IntegralActionController>(H, std::move(inner),
                                                    limit_or(limits.min, m, -inf, "the lower"),
                                                    limit_or(limits.max, m, inf, "the upper"), L_r);
}

}  // namespace smc
