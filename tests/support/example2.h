#pragma once
// The paper's example 2 (plants/aircraft_longitudinal/examples/example2.toml) as TOML text at a
// 4 ms step: a quarter of the flights' cost, which matters under the sanitizers, and the same
// questions. The studies' tests (tune, compare) fly it.

#include <string>

namespace smc::test {

/// Example 2 with `[requirements] bounds = <bounds>` (a TOML array of bound strings).
inline std::string example2_at_4ms(
    const std::string& bounds = R"(["max_abs_error.h <= 50", "state_deviation.u.max_abs <= 10"])") {
  return R"(
[plant]
plugin = "aircraft_longitudinal"
[surface]
Q = "identity"
[reaching]
lambda = [-3.0, -3.0]
rho = 10.0
nonlinear_on = "state"
[smoothing]
delta = 0.5
[reference]
output = "h"
kind = "ramp_hold"
rate = 50.0
hold_after = 4.0
[simulation]
t_final = 15.0
dt = 0.004
[requirements]
bounds = )" +
         bounds + "\n";
}

}  // namespace smc::test
