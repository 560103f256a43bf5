#pragma once
// Shared checks of the command signals.

#include <smc/base/error.h>
#include <cmath>
#include <string>

namespace smc::detail {

inline void check_finite(double v, const char* component, const char* parameter) {
  if (!std::isfinite(v)) throw ParameterError(component, parameter, "must be finite");
}

}  // namespace smc::detail
