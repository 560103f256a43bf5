#pragma once
// Step arithmetic shared by the simulation loop and its option checks, and the loop's bound.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace smc::detail {

// n such that n·step = span to 1e-9 relative, or -1 (also for a ratio beyond a long long's
// range, or NaN, which no cast may see).
inline long long multiple_of(double span, double step) {
  const double ratio = span / step;
  const double n = std::round(ratio);
  if (!(n >= 1.0 && n <= 9.0e18) || std::abs(ratio - n) > 1e-9 * std::max(1.0, n)) return -1;
  return static_cast<long long>(n);
}

// Every entry finite and within ±limit (NaN fails the comparison).
inline bool within(const Eigen::VectorXd& x, double limit) {
  bool ok = true;
  for (Eigen::Index i = 0; i < x.size(); ++i) ok &= std::abs(x(i)) <= limit;
  return ok;
}

}  // namespace smc::detail
