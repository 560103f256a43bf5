// Tests of linalg::balance: the result is exactly D⁻¹ M D with D a diagonal of powers of 2, its
// off-diagonal row and column 1-norms agree to within the documented factor 4, the eigenvalues
// are those of M (Eigen's EigenSolver on the original, to 1e-10 ‖M‖), and matrices that need no
// scaling are returned unchanged.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/linalg/balance.h>
#include <support/random.h>
#include <support/schur_checks.h>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include "support/reference.h"

namespace smc::linalg {
namespace {
namespace balance_test {

using smc::test::eigenvalue_distance;
using smc::test::randn;

bool power_of_two(double x) {
  int e = 0;
  return x > 0.0 && std::frexp(x, &e) == 0.5;
}

// Largest ratio max(r_i / c_i, c_i / r_i) of off-diagonal row and column 1-norms (rows and
// columns that are zero off the diagonal are skipped, as balance() skips them).
double worst_imbalance(const Eigen::MatrixXd& M) {
  double worst = 1.0;
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    double c = 0.0;
    double r = 0.0;
    for (Eigen::Index k = 0; k < M.rows(); ++k) {
      if (k == i) continue;
      c += std::abs(M(k, i));
      r += std::abs(M(i, k));
    }
    if (c == 0.0 || r == 0.0) continue;
    worst = std::max(worst, std::max(r / c, c / r));
  }
  return worst;
}

void check_balanced(const Eigen::MatrixXd& M) {
  Eigen::MatrixXd B = M;
  const Eigen::VectorXd d = balance(B);
  ASSERT_EQ(d.size(), M.rows());
  for (Eigen::Index i = 0; i < d.size(); ++i) EXPECT_TRUE(power_of_two(d(i))) << d(i);
  // Exactly the similarity D⁻¹ M D (scaling by powers of 2 does not round).
  const Eigen::MatrixXd expected = d.cwiseInverse().asDiagonal() * M * d.asDiagonal();
  EXPECT_EQ(B, expected);
  EXPECT_LE(worst_imbalance(B), 4.0);
  // Same eigenvalues; those of the unbalanced M carry errors of order ε ‖M‖ (times their
  // condition numbers), hence the tolerance.
  const Eigen::VectorXcd before = smc::test::ref::eigenvalues(M);
  const Eigen::VectorXcd after = smc::test::ref::eigenvalues(B);
  EXPECT_LE(eigenvalue_distance(before, after), 1e-10 * std::max(1.0, M.norm()));
}

TEST(Balance, BadlyScaledMatricesAreBalanced) {
  std::mt19937 gen(12);
  std::uniform_int_distribution<int> exponent(-30, 30);
  for (const int n : {2, 3, 6, 12, 30}) {
    for (int trial = 0; trial < 5; ++trial) {
      SCOPED_TRACE("n=" + std::to_string(n) + " trial=" + std::to_string(trial));
      Eigen::VectorXd s(n);
      for (int i = 0; i < n; ++i) s(i) = std::ldexp(1.0, exponent(gen));
      s(0) = std::ldexp(1.0, -30);  // at least one pair of very different scales
      s(n - 1) = std::ldexp(1.0, 30);
      const Eigen::MatrixXd M = s.asDiagonal() * randn(gen, n, n) * s.cwiseInverse().asDiagonal();
      ASSERT_GT(worst_imbalance(M), 4.0) << "the case should need balancing";
      check_balanced(M);
      // Balancing shrinks the norm of such a matrix by orders of magnitude.
      Eigen::MatrixXd B = M;
      balance(B);
      EXPECT_LT(B.norm(), 1e-3 * M.norm());
    }
  }
}

TEST(Balance, BalancedMatricesAreLeftAlone) {
  std::mt19937 gen(3);
  const Eigen::MatrixXd R = randn(gen, 7, 7);
  for (const Eigen::MatrixXd& M :
       {Eigen::MatrixXd(R + R.transpose()), Eigen::MatrixXd(R - R.transpose()),
        Eigen::MatrixXd(Eigen::MatrixXd::Zero(4, 4)),
        Eigen::MatrixXd(Eigen::MatrixXd::Identity(5, 5)),
        Eigen::MatrixXd(Eigen::MatrixXd::Constant(1, 1, -3.0))}) {
    Eigen::MatrixXd B = M;
    const Eigen::VectorXd d = balance(B);
    EXPECT_EQ(d, Eigen::VectorXd::Ones(M.rows()));
    EXPECT_EQ(B, M);
  }
  Eigen::MatrixXd empty(0, 0);
  EXPECT_EQ(balance(empty).size(), 0);
}

TEST(Balance, RowsAndColumnsZeroOffTheDiagonalAreNotScaled) {
  // Column 0 is zero off the diagonal (e0 is an eigenvector), row 3 too.
  Eigen::MatrixXd M(4, 4);
  M << 2.0, 1e6, -3e6, 5e5,   //
      0.0, 1.0, 1e-6, 2e-6,   //
      0.0, 4e-6, -1.0, 1e-6,  //
      0.0, 0.0, 0.0, 3.0;
  Eigen::MatrixXd B = M;
  const Eigen::VectorXd d = balance(B);
  EXPECT_EQ(d(0), 1.0);
  EXPECT_EQ(d(3), 1.0);
  check_balanced(M);
}

TEST(Balance, HamiltonianOfAScaledPlant) {
  // The Hamiltonian of a plant in badly scaled units: balancing undoes most of the scaling.
  std::mt19937 gen(8);
  const int n = 5;
  Eigen::VectorXd s(n);
  s << 1e-3, 1.0, 1e2, 1e4, 1e-1;
  const Eigen::MatrixXd A = s.asDiagonal() * randn(gen, n, n) * s.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd B = s.asDiagonal() * randn(gen, n, 2);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, -B * B.transpose(), -Q, -A.transpose();
  check_balanced(H);
}

TEST(Balance, RejectsBadInput) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Ones(2, 3);
  EXPECT_THROW(balance(M), InvalidArgument);
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(3, 3);
  N(0, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(balance(N), InvalidArgument);
  N(0, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(balance(N), InvalidArgument);
}

}  // namespace balance_test
}  // namespace
}  // namespace smc::linalg
