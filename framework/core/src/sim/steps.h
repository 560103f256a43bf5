#pragma once
// Step arithmetic shared by the simulation loop and its option checks.

#include <algorithm>
#include <cmath>

namespace smc::detail {

// n such that n·step = span to 1e-9 relative, or -1.
inline long long multiple_of(double span, double step) {
  const double ratio = span / step;
  const double n = std::round(ratio);
  if (n < 1.0 || std::abs(ratio - n) > 1e-9 * std::max(1.0, n)) return -1;
  return static_cast<long long>(n);
}

}  // namespace smc::detail
