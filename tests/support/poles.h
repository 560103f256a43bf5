#pragma once
// Comparing pole sets whose order is not defined.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace smc::test {

// Max relative distance |λ − p| / max(1, |p|) from each requested pole p to a distinct
// eigenvalue λ (requested poles in turn take the nearest unused one); ∞ if sizes differ.
inline double pole_error(const Eigen::VectorXcd& requested, const Eigen::VectorXcd& eigenvalues) {
  if (requested.size() != eigenvalues.size()) return std::numeric_limits<double>::infinity();
  std::vector<bool> used(static_cast<std::size_t>(eigenvalues.size()), false);
  double worst = 0.0;
  for (const std::complex<double>& p : requested) {
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < eigenvalues.size(); ++j) {
      if (used[static_cast<std::size_t>(j)]) continue;
      if (best < 0 || std::abs(eigenvalues(j) - p) < std::abs(eigenvalues(best) - p)) best = j;
    }
    used[static_cast<std::size_t>(best)] = true;
    worst = std::max(worst, std::abs(eigenvalues(best) - p) / std::max(1.0, std::abs(p)));
  }
  return worst;
}

}  // namespace smc::test
