#pragma once
// Shared checks of the smoothing schemes.

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <cmath>
#include <string>

namespace smc::detail {

inline double sgn(double v) {
  return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

/// A width δ that is finite and > 0 (or ≥ 0 with `zero_ok`).
inline void check_width(double w, const char* component, bool zero_ok, const char* meaning) {
  if (!std::isfinite(w) || w < 0.0 || (!zero_ok && w == 0.0)) {
    throw ParameterError(component, "delta",
                         std::string("must be ") + (zero_ok ? ">= 0" : "> 0") + " (" + meaning +
                             ") and finite, got " + format_number(w));
  }
}

}  // namespace smc::detail
