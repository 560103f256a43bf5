#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/perturbation.h>
#include <cmath>
#include <numbers>

#include "sim/perturbed.h"

namespace smc {

void validate(const MeasurementNoise& noise, Eigen::Index n) {
  const auto sized = [&](const Eigen::VectorXd& v, const char* what) {
    if (v.size() != 0 && v.size() != n) {
      throw InvalidArgument(std::string("measurement noise ") + what + " has " +
                            plural(v.size(), "entry") + " for a plant of " + plural(n, "state"));
    }
    if (!v.allFinite())
      throw InvalidArgument(std::string("measurement noise ") + what + " must be finite");
  };
  sized(noise.std, "std");
  sized(noise.bias, "bias");
  if (noise.std.size() > 0 && noise.std.minCoeff() < 0.0) {
    throw InvalidArgument("measurement noise std must be >= 0 (a standard deviation), got " +
                          format_number(noise.std.minCoeff()));
  }
  if (!(noise.bandwidth_hz >= 0.0) || !std::isfinite(noise.bandwidth_hz)) {
    throw InvalidArgument(
        "measurement noise bandwidth_hz must be >= 0 (0: white at the control "
        "rate), got " +
        format_number(noise.bandwidth_hz));
  }
}

void validate(const Disturbance& d, Eigen::Index n, Eigen::Index m) {
  if (!d.active()) return;
  if (d.input >= 0) {
    if (d.input >= m) {
      throw InvalidArgument("the disturbance's input " + std::to_string(d.input) +
                            " does not exist: the plant has " + plural(m, "input"));
    }
    if (d.C.size() != 0)
      throw InvalidArgument("a disturbance acts on an input or through C, not both");
    return;
  }
  if (d.C.size() != n) {
    throw InvalidArgument("the disturbance matrix C has " + plural(d.C.size(), "entry") +
                          " for a plant of " + plural(n, "state") +
                          "; give one per state, or an input");
  }
  if (!d.C.allFinite()) throw InvalidArgument("the disturbance matrix C must be finite");
}

namespace detail {

NoiseGenerator::NoiseGenerator(const MeasurementNoise& noise, Eigen::Index n, double period)
    : std_(noise.std.size() ? noise.std : Eigen::VectorXd::Zero(n)),
      bias_(noise.bias.size() ? noise.bias : Eigen::VectorXd::Zero(n)),
      w_(n),
      rng_(noise.seed) {
  a_ = noise.bandwidth_hz > 0.0 ? std::exp(-2.0 * std::numbers::pi * noise.bandwidth_hz * period)
                                : 0.0;
  b_ = std::sqrt(1.0 - a_ * a_);
  for (Eigen::Index i = 0; i < n; ++i) w_(i) = std_(i) * normal();  // Stationary start.
}

double NoiseGenerator::normal() {
  if (spare_ready_) {
    spare_ready_ = false;
    return spare_;
  }
  // Marsaglia's polar method on 53-bit uniforms in (−1, 1): the same numbers on every standard
  // library (std::normal_distribution is implementation-defined), without sin and cos.
  double u, v, q;
  do {
    u = static_cast<double>(rng_() >> 11) * 0x1.0p-52 - 1.0;
    v = static_cast<double>(rng_() >> 11) * 0x1.0p-52 - 1.0;
    q = u * u + v * v;
  } while (q >= 1.0 || q == 0.0);
  const double f = std::sqrt(-2.0 * std::log(q) / q);
  spare_ = v * f;
  spare_ready_ = true;
  return u * f;
}

void NoiseGenerator::measure(const Eigen::VectorXd& x, Eigen::VectorXd& measured) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    measured(i) = x(i) + bias_(i) + w_(i);
    if (std_(i) > 0.0) w_(i) = a_ * w_(i) + b_ * std_(i) * normal();
  }
}

DisturbedPlant::DisturbedPlant(const Plant& inner, const Disturbance& d)
    : inner_(inner), d_(d), u_(inner.num_inputs()) {
  configure({});
}

void DisturbedPlant::do_actual_inputs(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u,
                                      Eigen::Ref<Eigen::VectorXd> actual) const {
  inner_.actual_inputs(x, u, actual);
}

void DisturbedPlant::do_derivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                    const Eigen::Ref<const Eigen::VectorXd>& u,
                                    Eigen::Ref<Eigen::VectorXd> dx) const {
  const double v = d_.signal->value(t);
  if (d_.input >= 0) {
    u_ = u;
    u_(d_.input) += v;
    inner_.derivatives(t, x, u_, dx);
    return;
  }
  inner_.derivatives(t, x, u, dx);
  dx += v * d_.C;
}

}  // namespace detail

}  // namespace smc
