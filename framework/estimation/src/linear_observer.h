#pragma once
// The sampled linear observer shared by the Luenberger and Kalman estimators: the current
// estimator of the exact ZOH model, on deviations from the operating point,
//   x̃⁻[k] = Φ x̃[k−1] + Γ ũ[k−1],   x̃[k] = x̃⁻[k] + M (ỹ[k] − C x̃⁻[k])  (at sensor samples),
// whose error obeys e⁺ = (I − M C) Φ_s e over a sensor period, Φ_s = e^{A T_s}.

#include <smc/core/estimator.h>
#include <smc/linalg/c2d.h>
#include <string>

namespace smc::detail {

class LinearObserver final : public Estimator {
 public:
  /// `M` (n×q) is the gain of the correction at the sensor period.
  LinearObserver(std::string description, const EstimatorContext& context, Eigen::MatrixXd M);

  Eigen::Index num_states() const override { return Phi_.rows(); }
  Eigen::Index num_inputs() const override { return Gamma_.cols(); }
  Eigen::Index num_outputs() const override { return C_.rows(); }
  std::string describe() const override { return description_; }
  void reset(const Eigen::Ref<const Eigen::VectorXd>& x0) override;
  void sample(const Eigen::Ref<const Eigen::VectorXd>& y, bool fresh,
              const Eigen::Ref<const Eigen::VectorXd>& u, double Ts,
              Eigen::Ref<Eigen::VectorXd> x_hat, Eigen::Ref<Eigen::VectorXd> signals) override;
  /// Kind "linear_observer": Phi and Gamma (the ZOH model at the control period), C, M, the
  /// operating point x_op, u_op and y_op = C x_op, and sensor_every, the sensor period in
  /// control periods (a correction at the first sample and every sensor_every-th after it).
  CodeModel code_model() const override;

 private:
  std::string description_;
  Eigen::MatrixXd Phi_, Gamma_, C_, M_;
  Eigen::VectorXd x_op_, u_op_, y_op_;
  Eigen::VectorXd x_, predicted_, du_, innovation_;  // x̃ and the work of a step.
  double sensor_every_ = 1.0;  // The sensor period in control periods (for code_model()).
  bool first_ = true;
};

/// The ZOH model of the context's linear model at its sensor period (its Φ_s designs the gain).
linalg::SampledModel sensor_model(const EstimatorContext& context);

/// The context checked for the members: sizes of A, B, C, x_op, u_op, names, positive periods.
/// @throws InvalidArgument naming what disagrees.
void check_context(const EstimatorContext& context, const char* estimator);

/// The eigenvalues of `M` for a description, e.g. "[0.9, 0.8 +- 0.1i]".
std::string pole_text(const Eigen::VectorXcd& poles);

}  // namespace smc::detail
