#pragma once
// The aircraft of paper example 2 as a plant that does not step itself: the plugin's info and
// nominal model, forwarded, and its truth derivatives and actual inputs written out here (the
// plugin's own arithmetic), without SMC_PLANT_RK4_STEP. A simulation with it takes the generic
// RK4 path, four calls through Plant::derivatives per step.

#include <smc/core/plant.h>
#include <Eigen/Core>
#include <algorithm>
#include <memory>

namespace smc_bench {

/// The loaded aircraft plugin's truth model, nominal, stepped through derivatives().
/// (The plugin's actual inputs: the clamped elevator deflection and the throttle position.)
class GenericAircraft final : public smc::Plant {
 public:
  /// `aircraft`: the loaded aircraft_longitudinal plugin at its nominal parameters.
  explicit GenericAircraft(std::shared_ptr<const smc::Plant> aircraft)
      : inner_(std::move(aircraft)) {
    const smc::LinearModel model = inner_->linear_model();
    a_lo_ = model.A.topLeftCorner<5, 5>();
    b_lo_ = model.A.block<5, 2>(0, 5);  // B_LO C_ACT with C_ACT = [I2 0].
    bandwidth_ = model.B(5, 0);
    engine_a_ = Eigen::Vector2d(model.A(7, 6), model.A(7, 7));
    engine_b_ = model.B(7, 1);
    const smc::PlantInfo info = inner_->info();
    elevator_min_ = info.input_min.at(0);
    elevator_max_ = info.input_max.at(0);
    configure({});
  }

 protected:
  smc::PlantInfo do_info() const override { return inner_->info(); }
  smc::LinearModel do_linear_model() const override { return inner_->linear_model(); }
  void do_actual_inputs(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& /*u*/,
                        Eigen::Ref<Eigen::VectorXd> actual) const override {
    actual(0) = std::clamp(x(5), elevator_min_, elevator_max_);
    actual(1) = x(6);
  }
  // The plugin's do_derivatives, entry by entry.
  void do_derivatives(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    const Eigen::Matrix<double, 5, 1> airframe = x.head<5>();
    const double elevator = x(5);
    const Eigen::Vector2d effectors(std::clamp(elevator, elevator_min_, elevator_max_), x(6));
    dx.head<5>() = a_lo_ * airframe + b_lo_ * effectors;
    dx(5) = bandwidth_ * (u(0) - elevator);
    dx(6) = x(7);
    dx(7) = engine_a_(0) * x(6) + engine_a_(1) * x(7) + engine_b_ * u(1);
  }

 private:
  std::shared_ptr<const smc::Plant> inner_;
  Eigen::Matrix<double, 5, 5> a_lo_;
  Eigen::Matrix<double, 5, 2> b_lo_;
  double bandwidth_ = 0.0;
  Eigen::Vector2d engine_a_;
  double engine_b_ = 0.0;
  double elevator_min_ = 0.0, elevator_max_ = 0.0;
};

}  // namespace smc_bench
