// Integral action in flight: the integral of the tracking error, a state of the controller.

#include <smc/base/error.h>
#include <smc/core/integral_action.h>
#include <vector>

namespace smc {

namespace {

class IntegralActionController final : public Controller {
 public:
  IntegralActionController(const Eigen::MatrixXd& H, std::unique_ptr<Controller> inner)
      : H_(H),
        inner_(std::move(inner)),
        p_(H.rows()),
        n_(H.cols()),
        xa_(Eigen::VectorXd::Zero(p_ + n_)) {}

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
};

}  // namespace

std::unique_ptr<Controller> make_integral_action_controller(const Eigen::MatrixXd& H,
                                                            std::unique_ptr<Controller> inner) {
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
  return std::make_unique<IntegralActionController>(H, std::move(inner));
}

}  // namespace smc
