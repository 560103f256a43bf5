#pragma once
/// @file perturbation.h
/// The two perturbation terms of the paper's Eq. 21 that the plant model does not hold:
/// measurement error w on the state the controller sees, and a disturbance v acting on the
/// plant. Both are options of a simulation (SimulationOptions::noise, ::disturbance).

#include <smc/core/reference.h>
#include <Eigen/Core>
#include <cstdint>
#include <memory>

namespace smc {

/// Measurement error w: the controller sees x + bias + w, where each w_i is a first-order
/// Gauss-Markov process at the control rate, w_{k+1} = a w_k + std_i √(1 − a²) ξ_k with
/// a = exp(−2π bandwidth_hz T_s), started in its stationary law: its standard deviation is
/// std_i and its spectrum falls off above bandwidth_hz (bandwidth_hz = 0: white at the control
/// rate, a = 0). ξ is standard normal from std::mt19937_64 seeded with `seed` (Marsaglia's
/// polar method), so
/// a seed gives the same noise on every machine and thread. The metrics see the true state.
struct MeasurementNoise {
  Eigen::VectorXd std;   ///< Per state, ≥ 0, in the state's unit; empty for no random part.
  Eigen::VectorXd bias;  ///< Per state, in the state's unit; empty for none.
  double bandwidth_hz = 0.0;
  std::uint64_t seed = 1;
  bool active() const { return std.size() > 0 || bias.size() > 0; }
};

/// A disturbance v(t), a signal (from references()) added to one input as it enters the plant
/// (`input` ≥ 0), or entering the dynamics as ẋ = f(t, x, u) + C v(t) (`C`, one entry per
/// state). The controller does not know it; the inputs logged are the controller's.
struct Disturbance {
  std::shared_ptr<const Reference> signal;  ///< None: no disturbance.
  Eigen::Index input = -1;                  ///< The input it adds to, or −1 to use C.
  Eigen::VectorXd C;                        ///< Per state, when input is −1.
  bool active() const { return signal != nullptr; }
};

/// @throws InvalidArgument naming the field: std or bias of the wrong size, a negative or
///         non-finite std, a non-finite bias, a negative or non-finite bandwidth.
void validate(const MeasurementNoise& noise, Eigen::Index num_states);

/// @throws InvalidArgument: an input index out of range, C of the wrong size or non-finite,
///         both or neither of input and C given.
void validate(const Disturbance& disturbance, Eigen::Index num_states, Eigen::Index num_inputs);

}  // namespace smc
