#pragma once
// The perturbations of a run, internal to the simulator: the noise the controller's
// measurement carries, and the plant as the disturbance changes it. Nothing allocates after
// construction.

#include <smc/core/perturbation.h>
#include <smc/core/plant.h>
#include <random>

namespace smc::detail {

/// w at the control instants.
class NoiseGenerator {
 public:
  NoiseGenerator(const MeasurementNoise& noise, Eigen::Index n, double control_period);
  /// measured = x + bias + w_k, then advances w to the next control instant.
  void measure(const Eigen::VectorXd& x, Eigen::VectorXd& measured);

 private:
  double normal();
  Eigen::VectorXd std_, bias_, w_;
  double a_ = 0.0, b_ = 1.0;
  std::mt19937_64 rng_;
  bool spare_ready_ = false;
  double spare_ = 0.0;
};

/// The plant with v(t) added: to an input, or as C v(t) to the derivatives.
class DisturbedPlant final : public Plant {
 public:
  DisturbedPlant(const Plant& inner, const Disturbance& disturbance);

 private:
  PlantInfo do_info() const override { return inner_.info(); }
  LinearModel do_linear_model() const override { return inner_.linear_model(); }
  OperatingPoint do_operating_point() const override { return inner_.operating_point(); }
  void do_actual_inputs(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u,
                        Eigen::Ref<Eigen::VectorXd> actual) const override;
  void do_derivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override;

  const Plant& inner_;
  Disturbance d_;
  mutable Eigen::VectorXd u_;  // u with v added (one simulation uses one instance).
};

}  // namespace smc::detail
