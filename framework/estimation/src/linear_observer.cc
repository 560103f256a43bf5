#include <smc/base/error.h>
#include <smc/base/format.h>

#include "linear_observer.h"

#include <cmath>

namespace smc::detail {

void check_context(const EstimatorContext& c, const char* estimator) {
  const std::string who = std::string(estimator) + ": ";
  validate(c.model);
  const Eigen::Index n = c.model.num_states(), m = c.model.num_inputs();
  if (c.C.cols() != n || c.C.rows() == 0 || !c.C.allFinite()) {
    throw InvalidArgument(who + "C must be finite with " + plural(n, "column") + ", got " +
                          std::to_string(c.C.rows()) + "x" + std::to_string(c.C.cols()));
  }
  if (static_cast<Eigen::Index>(c.output_names.size()) != c.C.rows()) {
    throw InvalidArgument(who + plural(static_cast<Eigen::Index>(c.output_names.size()), "name") +
                          " for " + plural(c.C.rows(), "output"));
  }
  if (c.x_op.size() != n || c.u_op.size() != m) {
    throw InvalidArgument(who + "the operating point has " + plural(c.x_op.size(), "state") +
                          " and " + plural(c.u_op.size(), "input") + " for a model of " +
                          plural(n, "state") + " and " + plural(m, "input"));
  }
  if (!(c.period > 0.0) || !std::isfinite(c.period) || !(c.sensor_period >= c.period) ||
      !std::isfinite(c.sensor_period)) {
    throw InvalidArgument(who + "the control period (" + format_number(c.period) +
                          ") must be > 0 and the sensor period (" + format_number(c.sensor_period) +
                          ") a multiple of it");
  }
  if (c.noise_std.size() != 0 && c.noise_std.size() != c.C.rows()) {
    throw InvalidArgument(who + "the noise has " + plural(c.noise_std.size(), "entry") + " for " +
                          plural(c.C.rows(), "output"));
  }
}

linalg::SampledModel sensor_model(const EstimatorContext& c) {
  return linalg::c2d(c.model.A, c.model.B, c.sensor_period);
}

std::string pole_text(const Eigen::VectorXcd& poles) {
  return format_complex_list(poles, 4);
}

LinearObserver::LinearObserver(std::string description, const EstimatorContext& c,
                               Eigen::MatrixXd M)
    : description_(std::move(description)),
      C_(c.C),
      M_(std::move(M)),
      x_op_(c.x_op),
      u_op_(c.u_op) {
  const linalg::SampledModel d = linalg::c2d(c.model.A, c.model.B, c.period);
  Phi_ = d.Phi;
  Gamma_ = d.Gamma;
  y_op_ = C_ * x_op_;
  sensor_every_ = std::round(c.sensor_period / c.period);  // A multiple of it (check_context).
  const Eigen::Index n = Phi_.rows();
  x_ = Eigen::VectorXd::Zero(n);
  predicted_ = Eigen::VectorXd::Zero(n);
  du_ = Eigen::VectorXd::Zero(Gamma_.cols());
  innovation_ = Eigen::VectorXd::Zero(C_.rows());
}

void LinearObserver::reset(const Eigen::Ref<const Eigen::VectorXd>& x0) {
  x_ = x0 - x_op_;
  first_ = true;
}

void LinearObserver::sample(const Eigen::Ref<const Eigen::VectorXd>& y, bool fresh,
                            const Eigen::Ref<const Eigen::VectorXd>& u, double /*Ts*/,
                            Eigen::Ref<Eigen::VectorXd> x_hat,
                            Eigen::Ref<Eigen::VectorXd> /*signals*/) {
  if (!first_) {  // The first instant has no interval behind it: correct only.
    du_ = u - u_op_;
    predicted_.noalias() = Phi_ * x_;
    predicted_.noalias() += Gamma_ * du_;
    x_ = predicted_;
  }
  first_ = false;
  if (fresh) {
    innovation_ = y - y_op_;
    innovation_.noalias() -= C_ * x_;
    x_.noalias() += M_ * innovation_;
  }
  x_hat = x_ + x_op_;
}

CodeModel LinearObserver::code_model() const {
  CodeModel model;
  model.kind = "linear_observer";
  model.add("Phi", Phi_).add("Gamma", Gamma_).add("C", C_).add("M", M_);
  model.add("x_op", x_op_).add("u_op", u_op_).add("y_op", y_op_);
  model.add("sensor_every", sensor_every_);
  return model;
}

}  // namespace smc::detail
