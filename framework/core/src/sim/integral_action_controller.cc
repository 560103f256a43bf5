// Integral action in flight: the integral of the tracking error, a state of the controller.

#include <smc/base/error.h>
#include <smc/core/integral_action.h>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace smc {

namespace {

class IntegralActionController final : public Controller {
 public:
  IntegralActionController(const Eigen::MatrixXd& H, std::unique_ptr<Controller> inner,
                           Eigen::VectorXd u_min, Eigen::VectorXd u_max)
      : H_(H),
        inner_(std::move(inner)),
        p_(H.rows()),
        n_(H.cols()),
        xa_(Eigen::VectorXd::Zero(p_ + n_)),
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

  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double Ts, Eigen::Ref<Eigen::VectorXd> u,
              Eigen::Ref<Eigen::VectorXd> s) override {
    xa_.tail(n_) = x;  // xa_ = [x_r; x]; x_r is kept in its head.
    inner_->sample(xa_, r, Ts, u, s);
    for (Eigen::Index j = 0; j < u.size(); ++j) {
      if (!(u(j) >= u_min_(j) && u(j) <= u_max_(j))) return;  // Saturating: hold x_r.
    }
    for (Eigen::Index i = 0; i < p_; ++i) xa_(i) += Ts * (r(i) - H_.row(i).dot(x));
  }

  void reset() override {
    xa_.setZero();
    inner_->reset();
  }

 private:
  Eigen::MatrixXd H_;
  std::unique_ptr<Controller> inner_;
  Eigen::Index p_, n_;
  Eigen::VectorXd xa_;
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
                                                            const InputLimits& limits) {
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
  const double inf = std::numeric_limits<double>::infinity();
  return std::make_unique<IntegralActionController>(H, std::move(inner),
                                                    limit_or(limits.min, m, -inf, "the lower"),
                                                    limit_or(limits.max, m, inf, "the upper"));
}

}  // namespace smc
