// Tests of pinv and rank: the four Penrose identities and the rank threshold.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/linalg/pinv.h>
#include <support/random.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include "support/reference.h"

namespace {
namespace pinv_test {

using smc::test::randn;

using Eigen::Index;
using smc::InvalidArgument;
using smc::linalg::pinv;
using smc::linalg::rank;
using ::testing::HasSubstr;

// Random rows×cols matrix of rank r (a product of Gaussian factors).
Eigen::MatrixXd random_of_rank(std::mt19937& gen, Index rows, Index cols, Index r) {
  return randn(gen, rows, r) * randn(gen, r, cols);
}

// M X M = M, X M X = X, (M X)ᵀ = M X, (X M)ᵀ = X M. Gaussian factors keep the nonzero singular
// values within a few orders of magnitude, so each identity holds to ≈ κ·ε; 1e-10 relative
// (scaled by ‖M‖·‖X‖ where both appear) leaves a wide margin.
void expect_penrose(const Eigen::MatrixXd& M, const Eigen::MatrixXd& X) {
  ASSERT_EQ(X.rows(), M.cols());
  ASSERT_EQ(X.cols(), M.rows());
  const double nm = M.norm();
  const double nx = X.norm();
  const double tol = 1e-10;
  EXPECT_LE((M * X * M - M).norm(), tol * nm * nx * nm);
  EXPECT_LE((X * M * X - X).norm(), tol * nx * nm * nx);
  const Eigen::MatrixXd MX = M * X;
  const Eigen::MatrixXd XM = X * M;
  EXPECT_LE((MX - MX.transpose()).norm(), tol * nm * nx);
  EXPECT_LE((XM - XM.transpose()).norm(), tol * nm * nx);
}

TEST(PinvTest, PenroseIdentitiesFullRank) {
  struct Shape {
    Index rows, cols;
  };
  for (const Shape s : {Shape{1, 1}, Shape{5, 5}, Shape{8, 3}, Shape{3, 8}, Shape{40, 17}}) {
    SCOPED_TRACE(std::to_string(s.rows) + "x" + std::to_string(s.cols));
    std::mt19937 gen(static_cast<unsigned>(s.rows * 100 + s.cols));
    const Eigen::MatrixXd M = randn(gen, s.rows, s.cols);
    const Eigen::MatrixXd X = pinv(M);
    expect_penrose(M, X);
    EXPECT_EQ(rank(M), std::min(s.rows, s.cols));
  }
}

TEST(PinvTest, SquareNonsingularIsTheInverse) {
  std::mt19937 gen(7);
  const Eigen::MatrixXd M = randn(gen, 6, 6);
  EXPECT_LE((pinv(M) * M - Eigen::MatrixXd::Identity(6, 6)).norm(), 1e-10);
}

TEST(PinvTest, PenroseIdentitiesRankDeficient) {
  struct Case {
    Index rows, cols, r;
  };
  for (const Case c : {Case{6, 6, 3}, Case{10, 4, 2}, Case{4, 10, 1}, Case{30, 20, 7}}) {
    SCOPED_TRACE(std::to_string(c.rows) + "x" + std::to_string(c.cols) + " rank " +
                 std::to_string(c.r));
    std::mt19937 gen(static_cast<unsigned>(c.rows * 1000 + c.cols * 10 + c.r));
    const Eigen::MatrixXd M = random_of_rank(gen, c.rows, c.cols, c.r);
    const Eigen::MatrixXd X = pinv(M);
    expect_penrose(M, X);
    EXPECT_EQ(rank(M), c.r);
    EXPECT_EQ(rank(X), c.r);
    // The least-squares solution of minimum norm lies in the row space of M.
    const Eigen::VectorXd b = randn(gen, c.rows, 1);
    const Eigen::VectorXd x = X * b;
    EXPECT_LE((M.transpose() * (M * x - b)).norm(), 1e-10 * M.norm() * M.norm() * x.norm());
  }
}

TEST(PinvTest, ZeroAndEmptyMatrices) {
  const Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(3, 2);
  EXPECT_EQ(pinv(Z), Eigen::MatrixXd::Zero(2, 3));
  EXPECT_EQ(rank(Z), 0);
  const Eigen::MatrixXd E(0, 4);
  EXPECT_EQ(pinv(E).rows(), 4);
  EXPECT_EQ(pinv(E).cols(), 0);
  EXPECT_EQ(rank(E), 0);
}

TEST(PinvTest, ThresholdDecidesTheRank) {
  std::mt19937 gen(3);
  const Eigen::MatrixXd U = smc::test::ref::orthogonal_factor(randn(gen, 4, 4));
  const Eigen::MatrixXd V = smc::test::ref::orthogonal_factor(randn(gen, 3, 3));
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(4, 3);
  S.diagonal() << 2.0, 1.0, 1e-9;
  const Eigen::MatrixXd M = U * S * V.transpose();
  EXPECT_EQ(rank(M), 3);        // 1e-9 ≫ 4 ε
  EXPECT_EQ(rank(M, 1e-6), 2);  // 1e-9 < 1e-6 · 2
  // Truncating σ3 is the same as inverting the rank-2 part.
  Eigen::MatrixXd S2 = S;
  S2(2, 2) = 0.0;
  const Eigen::MatrixXd M2 = U * S2 * V.transpose();
  EXPECT_LE((pinv(M, 1e-6) - pinv(M2)).norm(), 1e-10);
  EXPECT_NEAR(pinv(M).norm() / std::sqrt(0.25 + 1.0 + 1e18), 1.0, 1e-5);  // σ3 kept
}

TEST(PinvTest, RejectsNonFinite) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Ones(2, 2);
  M(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(pinv(M), InvalidArgument);
  EXPECT_THROW(rank(M), InvalidArgument);
  try {
    pinv(M);
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("NaN or infinite"));
  }
}

}  // namespace pinv_test
}  // namespace
