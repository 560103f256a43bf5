#pragma once
// A small tuning under measurement noise on the linear plant plugin, for the tuner's tests:
// a double integrator whose slow position-sensor noise makes the final error depend on the
// realization, so that a gain tuned on one realization overfits it.

#include <cstddef>
#include <string>

namespace smc::test {

// x'' = u + d: a position x held at 1 against a 0.5 Hz disturbance d, with a position sensor
// whose slow noise (1 Hz) the loop follows. A faster reaching law rejects d better and passes
// more of the noise into u: the least-chattering gain meets the bound on the final error with
// no margin, on the noise it was tuned on.
inline const char* const kPlant = R"(
title = "noisy double integrator"
[plant]
plugin = "linear"
[plant.params]
A = [[0.0, 1.0], [0.0, 0.0]]
B = [[0.0], [1.0]]
state_names = ["x", "v"]
input_names = ["u"]
[surface]
designer = "pole_placement"
poles = [-2.0]
[reaching]
law = "unit_vector"
lambda = [-4.0]
rho = 0.0
[smoothing]
kind = "unit_vector_delta"
delta = 0.1
[reference]
output = "x"
kind = "step"
value = 1.0
[simulation]
t_final = 5.0
dt = 0.01
[simulation.disturbance]
input = "u"
kind = "sine"
amplitude = 1.0
frequency_hz = 0.5
)";

inline const char* const kNoise = R"(
[simulation.noise]
std = { x = 0.02 }
bandwidth_hz = 1.0
seed = 1
)";

inline const char* const kBound = "tracking.x.max_abs_final <= 0.05";

/// The tuning: reaching.lambda[0] in [-40, -0.5] against the chatter of u, subject to kBound
/// (no settled test), COBYLA alone (40 points), on `realizations` noise realizations, validated
/// on `validation` fresh ones; `noise` false leaves [simulation.noise] out.
inline std::string tuning(std::size_t realizations, std::size_t validation, bool noise = true) {
  return std::string(kPlant) + (noise ? kNoise : "") + R"(
[tune]
settled = false
constraints = [")" +
         kBound + R"("]
global = "none"
local = "LN_COBYLA"
local_evaluations = 40
sensitivity = false
noise_realizations = )" +
         std::to_string(realizations) +
         "\nvalidation_realizations = " + std::to_string(validation) + R"(
[[tune.variables]]
key = "reaching.lambda[0]"
min = -40.0
max = -0.5
[[tune.objective]]
metric = "chatter.inputs.u.total_variation_rate"
)";
}

}  // namespace smc::test
