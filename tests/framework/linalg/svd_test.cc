// The thin SVD against its definition and against an independent route to the singular
// values: the eigenvalues of the Gram matrix MᵀM (or MᴴM), by a symmetric eigensolver.

#include <smc/base/error.h>
#include <smc/linalg/svd.h>

#include <gtest/gtest.h>
#include <type_traits>

#include "support/reference.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <limits>
#include <random>

namespace smc::linalg {
namespace {
namespace svd_test {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Singular values from the Gram matrix: accurate for the large ones (relative to σmax).
template <typename Matrix>
Eigen::VectorXd gram_singular_values(const Matrix& M) {
  const Matrix G = M.rows() >= M.cols() ? Matrix(M.adjoint() * M) : Matrix(M * M.adjoint());
  Eigen::VectorXd ev;
  if constexpr (std::is_same_v<typename Matrix::Scalar, double>) {
    ev = test::ref::symmetric_eigenvalues(G);
  } else {
    ev = test::ref::hermitian_eigenvalues(G);
  }
  Eigen::VectorXd sv = ev.reverse().cwiseMax(0.0).cwiseSqrt();
  return sv;
}

TEST(Svd, ReconstructsAndIsOrthonormalForTallWideAndSquare) {
  std::mt19937 random(11);
  std::normal_distribution<double> normal;
  for (const auto& [r, c] : {std::pair{7, 3}, std::pair{3, 7}, std::pair{6, 6}, std::pair{1, 5},
                             std::pair{40, 12}, std::pair{12, 40}}) {
    SCOPED_TRACE(std::to_string(r) + "x" + std::to_string(c));
    Eigen::MatrixXd M(r, c);
    for (double& v : M.reshaped()) v = normal(random);
    const Svd d = svd(M);
    const Eigen::Index k = std::min(r, c);
    ASSERT_EQ(d.U.rows(), r);
    ASSERT_EQ(d.U.cols(), k);
    ASSERT_EQ(d.V.rows(), c);
    ASSERT_EQ(d.V.cols(), k);
    const double scale = 10.0 * std::max(r, c) * kEps;
    EXPECT_LE((d.U * d.S.asDiagonal() * d.V.transpose() - M).norm(), scale * M.norm());
    EXPECT_LE((d.U.transpose() * d.U - Eigen::MatrixXd::Identity(k, k)).norm(), scale);
    EXPECT_LE((d.V.transpose() * d.V - Eigen::MatrixXd::Identity(k, k)).norm(), scale);
    for (Eigen::Index i = 1; i < k; ++i) EXPECT_GE(d.S(i - 1), d.S(i));
    const Eigen::VectorXd ref = gram_singular_values(M);
    EXPECT_LE((d.S - ref).cwiseAbs().maxCoeff(), 1e3 * kEps * ref(0));
    EXPECT_LE((singular_values(M) - d.S).cwiseAbs().maxCoeff(), scale * d.S(0));
  }
}

TEST(Svd, ComplexSingularValuesMatchTheGramMatrix) {
  std::mt19937 random(5);
  std::normal_distribution<double> normal;
  for (const auto& [r, c] : {std::pair{5, 8}, std::pair{8, 5}, std::pair{6, 6}}) {
    Eigen::MatrixXcd M(r, c);
    for (auto& v : M.reshaped()) v = {normal(random), normal(random)};
    const Eigen::VectorXd sv = singular_values(M);
    const Eigen::VectorXd ref = gram_singular_values(M);
    ASSERT_EQ(sv.size(), std::min(r, c));
    EXPECT_LE((sv - ref).cwiseAbs().maxCoeff(), 1e3 * kEps * ref(0));
    // Unitary invariance: |det M| of a square M is the product of its singular values.
    if (r == c) {
      EXPECT_NEAR(sv.prod(), std::abs(M.determinant()), 1e-10 * sv.prod());
    }
  }
}

TEST(Svd, RankDeficientAndEmptyAndNonFinite) {
  Eigen::MatrixXd M(4, 3);
  M << 1, 2, 3, 2, 4, 6, 1, 0, 1, 0, 0, 0;  // Rank 2.
  const Eigen::VectorXd sv = singular_values(M);
  EXPECT_LE(sv(2), 10.0 * kEps * sv(0));
  EXPECT_GT(sv(1), 0.1);
  EXPECT_EQ(singular_values(Eigen::MatrixXd(0, 3)).size(), 0);
  EXPECT_EQ(svd(Eigen::MatrixXd(3, 0)).U.rows(), 3);
  Eigen::MatrixXd bad = M;
  bad(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(svd(bad), InvalidArgument);
  EXPECT_THROW(singular_values(bad), InvalidArgument);
}

}  // namespace svd_test
}  // namespace
}  // namespace smc::linalg
