#pragma once
// A flexible-joint arm as `smc new-plant` would give one: the link (q1) under gravity
// m g l sin q1, a spring K (q1 − q2) to the motor (q2), light damping, and the motor torque u
// clamped to ±u_max inside f. At rest u* = K (q2* − q1*) = m g l sin q1*.

#include <smc/core/plant.h>
#include <algorithm>
#include <cmath>

namespace smc::test {

class FlexibleArm final : public Plant {
 public:
  static constexpr double kMgl = 0.5 * 9.81 * 0.6;  // N·m: u* = 2.48 at q1 = 1 rad.
  static constexpr double kSpring = 100.0;          // N·m/rad.

  explicit FlexibleArm(double mgl = kMgl, double u_max = 10.0) : mgl_(mgl), u_max_(u_max) {}

 protected:
  PlantInfo do_info() const override {
    return {"flexible_arm",
            "1",
            "",
            {"q1", "q1dot", "q2", "q2dot"},
            {"rad", "rad/s", "rad", "rad/s"},
            {"u"},
            {"N·m"},
            {-u_max_},
            {u_max_}};
  }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    const double link = 1.0, motor = 1.0, damping = 0.1;  // kg m², kg m², N·m·s/rad.
    const double torque = std::clamp(u(0), -u_max_, u_max_);
    dx(0) = x(1);
    dx(1) = (-mgl_ * std::sin(x(0)) - kSpring * (x(0) - x(2)) - damping * x(1)) / link;
    dx(2) = x(3);
    dx(3) = (torque - kSpring * (x(2) - x(0)) - damping * x(3)) / motor;
  }

 private:
  double mgl_;
  double u_max_;
};

}  // namespace smc::test
