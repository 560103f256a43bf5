#pragma once
// Checks of real Schur forms M = Q T Qᵀ, shared by the real Schur and reordering tests.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

namespace smc::test {

// ‖Q T Qᵀ − M‖_F / (n ε ‖M‖_F); the absolute error over n ε for M = 0.
inline double schur_residual_over_n_eps(const Eigen::MatrixXd& M, const Eigen::MatrixXd& Q,
                                        const Eigen::MatrixXd& T) {
  const double n = static_cast<double>(std::max<Eigen::Index>(1, M.rows()));
  const double scale = M.norm() > 0.0 ? M.norm() : 1.0;
  return (Q * T * Q.transpose() - M).norm() / (scale * n * std::numeric_limits<double>::epsilon());
}

// ‖QᵀQ − I‖_F / (n ε).
inline double orthogonality_over_n_eps(const Eigen::MatrixXd& Q) {
  const double n = static_cast<double>(std::max<Eigen::Index>(1, Q.cols()));
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(Q.cols(), Q.cols());
  return (Q.transpose() * Q - I).norm() / (n * std::numeric_limits<double>::epsilon());
}

// T is upper quasi-triangular in standard form: exactly zero below the block diagonal, no two
// consecutive nonzero subdiagonal entries, every 2×2 block [a b; c a] with b c < 0.
inline void expect_standard_quasi_triangular(const Eigen::MatrixXd& T) {
  const Eigen::Index n = T.rows();
  ASSERT_EQ(T.cols(), n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j + 2; i < n; ++i) {
      EXPECT_EQ(T(i, j), 0.0) << "entry (" << i << ", " << j << ") below the block diagonal";
    }
  }
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (T(k + 1, k) == 0.0) continue;
    EXPECT_EQ(T(k, k), T(k + 1, k + 1)) << "2x2 block at " << k << " with unequal diagonal";
    EXPECT_LT(T(k, k + 1) * T(k + 1, k), 0.0) << "2x2 block at " << k << " with real eigenvalues";
    if (k + 2 < n) {
      EXPECT_EQ(T(k + 2, k + 1), 0.0) << "overlapping 2x2 blocks at " << k;
    }
    ++k;
  }
}

// Largest distance of a greedy pairing of two multisets of eigenvalues, relative to
// max(1, |expected|); ∞ when the sizes differ.
inline double eigenvalue_distance(const Eigen::VectorXcd& expected, const Eigen::VectorXcd& got) {
  if (expected.size() != got.size()) return std::numeric_limits<double>::infinity();
  std::vector<std::complex<double>> pool(got.data(), got.data() + got.size());
  double worst = 0.0;
  for (const std::complex<double>& e : expected) {
    auto best = std::min_element(pool.begin(), pool.end(), [&](const auto& a, const auto& b) {
      return std::abs(a - e) < std::abs(b - e);
    });
    worst = std::max(worst, std::abs(*best - e) / std::max(1.0, std::abs(e)));
    pool.erase(best);
  }
  return worst;
}

}  // namespace smc::test
