#pragma once
// Seeded random matrices for property tests.

#include <Eigen/Core>
#include <random>

namespace smc::test {

// rows×cols matrix of independent N(0, 1) entries, filled in storage (column-major) order.
inline Eigen::MatrixXd randn(std::mt19937& gen, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index k = 0; k < M.size(); ++k) M.data()[k] = normal(gen);
  return M;
}

}  // namespace smc::test
