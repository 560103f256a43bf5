#include "sim/integrator.h"

namespace smc::detail {

namespace {

class Rk4 final : public Integrator {
 public:
  explicit Rk4(Eigen::Index n) : k1_(n), k2_(n), k3_(n), k4_(n), tmp_(n) {}

  void advance(const Plant& plant, double t0, double t1, const Eigen::VectorXd& u,
               Eigen::VectorXd& x) override {
    const double h = t1 - t0;
    plant.derivatives(t0, x, u, k1_);
    tmp_ = x + (0.5 * h) * k1_;
    plant.derivatives(t0 + 0.5 * h, tmp_, u, k2_);
    tmp_ = x + (0.5 * h) * k2_;
    plant.derivatives(t0 + 0.5 * h, tmp_, u, k3_);
    tmp_ = x + h * k3_;
    plant.derivatives(t1, tmp_, u, k4_);
    x += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  }

 private:
  Eigen::VectorXd k1_, k2_, k3_, k4_, tmp_;
};

}  // namespace

std::unique_ptr<Integrator> make_rk4(Eigen::Index n) {
  return std::make_unique<Rk4>(n);
}

}  // namespace smc::detail
