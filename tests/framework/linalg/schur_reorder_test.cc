// Tests of linalg::swap_schur_blocks and linalg::reorder_real_schur: the reordered form is
// still a backward-stable real Schur form of the original matrix (kC = 10: ‖Q T Qᵀ − M‖_F ≤
// kC n ε ‖M‖_F, ‖QᵀQ − I‖_F ≤ kC n ε, standard quasi-triangular T), the selected eigenvalues come
// first, and the leading columns of Q span the same invariant subspace as the complex ordering
// of ordered_schur (to 1e-8: the subspaces of these cases are well conditioned).

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/schur.h>
#include <smc/linalg/schur_reorder.h>
#include <support/random.h>
#include <support/schur_checks.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>
#include "support/reference.h"

namespace smc::linalg {
namespace {
namespace schur_reorder_test {

using smc::test::eigenvalue_distance;
using smc::test::expect_standard_quasi_triangular;
using smc::test::orthogonality_over_n_eps;
using smc::test::randn;
using smc::test::schur_residual_over_n_eps;
using Complex = std::complex<double>;
using Predicate = std::function<bool(Complex)>;

constexpr double kC = 10.0;
constexpr double kEps = std::numeric_limits<double>::epsilon();

Eigen::MatrixXd random_orthogonal(std::mt19937& gen, int n) {
  return smc::test::ref::orthogonal_factor(randn(gen, n, n));
}

void expect_schur_of(const Eigen::MatrixXd& M, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& T) {
  EXPECT_LE(schur_residual_over_n_eps(M, Q, T), kC);
  EXPECT_LE(orthogonality_over_n_eps(Q), kC);
  expect_standard_quasi_triangular(T);
}

// Upper triangular with 2×2 standard blocks [a b; c a] (b c < 0) where `sizes` says so.
Eigen::MatrixXd quasi_triangular(std::mt19937& gen, const std::vector<int>& sizes,
                                 const std::vector<Complex>& values) {
  int n = 0;
  for (int s : sizes) n += s;
  Eigen::MatrixXd T = randn(gen, n, n).triangularView<Eigen::Upper>();
  int k = 0;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    if (sizes[b] == 1) {
      T(k, k) = values[b].real();
    } else {
      // b c = −im², with an asymmetric split to exercise the general standard form.
      const double im = values[b].imag();
      T(k, k) = T(k + 1, k + 1) = values[b].real();
      T(k, k + 1) = 2.0 * im;
      T(k + 1, k) = -0.5 * im;
    }
    k += sizes[b];
  }
  return T;
}

Eigen::VectorXcd block_eigenvalues(const Eigen::MatrixXd& T, Eigen::Index j, Eigen::Index size) {
  return schur_eigenvalues(T.block(j, j, size, size));
}

TEST(SwapSchurBlocks, EveryPairOfBlockSizes) {
  std::mt19937 gen(4);
  for (const int n1 : {1, 2}) {
    for (const int n2 : {1, 2}) {
      SCOPED_TRACE("n1=" + std::to_string(n1) + " n2=" + std::to_string(n2));
      const Complex v11 = n1 == 1 ? Complex(-1.5) : Complex(-1.5, 0.7);
      const Complex v22 = n2 == 1 ? Complex(2.0) : Complex(2.0, 1.3);
      // A 1×1 block above, one below: the swap must update the rows and columns around it.
      const Eigen::MatrixXd T0 = quasi_triangular(gen, {1, n1, n2, 1}, {0.3, v11, v22, -4.0});
      const Eigen::Index n = T0.rows();
      const Eigen::MatrixXd Q0 = random_orthogonal(gen, static_cast<int>(n));
      const Eigen::MatrixXd M = Q0 * T0 * Q0.transpose();
      Eigen::MatrixXd T = T0, Q = Q0;
      ASSERT_TRUE(swap_schur_blocks(T, Q, 1, n1, n2));
      expect_schur_of(M, Q, T);
      EXPECT_LE(eigenvalue_distance(block_eigenvalues(T0, 1 + n1, n2), block_eigenvalues(T, 1, n2)),
                1e-13);
      EXPECT_LE(eigenvalue_distance(block_eigenvalues(T0, 1, n1), block_eigenvalues(T, 1 + n2, n1)),
                1e-13);
      // The blocks outside the swap keep their eigenvalues exactly.
      EXPECT_EQ(T(0, 0), T0(0, 0));
      EXPECT_EQ(T(n - 1, n - 1), T0(n - 1, n - 1));
      // The new leading columns of Q span the invariant subspace of the moved eigenvalues.
      const Eigen::MatrixXd Q1 = Q.leftCols(1 + n2);
      EXPECT_LE((M * Q1 - Q1 * T.topLeftCorner(1 + n2, 1 + n2)).norm(), kC * n * kEps * M.norm());
    }
  }
}

TEST(SwapSchurBlocks, EqualScalarsAreANoOp) {
  Eigen::MatrixXd T(3, 3);
  T << 1.0, 2.0, 3.0, 0.0, 1.0, 4.0, 0.0, 0.0, 5.0;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd T0 = T;
  EXPECT_TRUE(swap_schur_blocks(T, Q, 0, 1, 1));
  EXPECT_EQ(T, T0);
  EXPECT_EQ(Q, Eigen::MatrixXd::Identity(3, 3));
}

TEST(SwapSchurBlocks, NearlyEqualEigenvaluesAndHugeCoupling) {
  // Blocks whose eigenvalues differ by 1e-17 .. 1e-6 with couplings up to 1e12: the Sylvester
  // equation is (nearly) singular, yet every swap must be backward stable. (xLAEXC's rejection
  // test did not trigger in 4·10⁵ such cases; rejection is exercised below.)
  std::mt19937 gen(23);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> exponent(-17.0, -6.0);
  int swapped = 0;
  for (int t = 0; t < 3000; ++t) {
    const int n1 = 1 + t % 2;
    const int n2 = 1 + (t / 2) % 2;
    const double re = normal(gen);
    const double im = std::abs(normal(gen)) + 0.1;
    const Complex v11 = n1 == 1 ? Complex(re) : Complex(re, im);
    const Complex v22 = Complex(re + std::pow(10.0, exponent(gen)) * normal(gen),
                                n2 == 1 ? 0.0 : im + std::pow(10.0, exponent(gen)) * normal(gen));
    Eigen::MatrixXd T = quasi_triangular(gen, {n1, n2}, {v11, v22});
    T.topRightCorner(n1, n2) *= std::pow(10.0, 12.0 + exponent(gen));
    const Eigen::MatrixXd T0 = T;
    Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n1 + n2, n1 + n2);
    if (!swap_schur_blocks(T, Q, 0, n1, n2)) {
      EXPECT_EQ(T, T0);
      continue;
    }
    ++swapped;
    expect_schur_of(T0, Q, T);
  }
  EXPECT_GT(swapped, 2900);
}

TEST(SwapSchurBlocks, RejectedSwapLeavesTheFormUnchanged) {
  // A non-finite coupling fails the acceptance test (a NaN comparison is false).
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(4, 4);
  T.topLeftCorner(2, 2) << 1.0, 2.0, -0.5, 1.0;
  T.bottomRightCorner(2, 2) << -1.0, 1.0, -3.0, -1.0;
  T.topRightCorner(2, 2) << 1.0, std::numeric_limits<double>::infinity(), 3.0, 2.0;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(4, 4);
  const Eigen::MatrixXd T0 = T;
  EXPECT_FALSE(swap_schur_blocks(T, Q, 0, 2, 2));
  EXPECT_EQ(T, T0);  // (∞ == ∞)
  EXPECT_EQ(Q, Eigen::MatrixXd::Identity(4, 4));
  // reorder_real_schur reports it instead of returning a wrong ordering.
  EXPECT_EQ(reorder_real_schur(T, Q, [](Complex l) { return l.real() < 0.0; }), std::nullopt);
}

TEST(SwapSchurBlocks, RejectsBadBlocks) {
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(3, 3);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW(swap_schur_blocks(T, Q, 1, 2, 1), InvalidArgument);
  EXPECT_THROW(swap_schur_blocks(T, Q, 0, 3, 1), InvalidArgument);
  EXPECT_THROW(swap_schur_blocks(T, Q, -1, 1, 1), InvalidArgument);
  Eigen::MatrixXd Qbad = Eigen::MatrixXd::Identity(3, 2);
  EXPECT_THROW(swap_schur_blocks(T, Qbad, 0, 1, 1), InvalidArgument);
}

// Reorders real_schur(M) by `select` and checks everything; returns the selected count.
Eigen::Index check_reorder(const Eigen::MatrixXd& M, const Predicate& select) {
  RealSchurForm s = real_schur(M);
  const std::optional<Eigen::Index> selected = reorder_real_schur(s.T, s.Q, select);
  EXPECT_TRUE(selected.has_value());
  if (!selected) return -1;
  const Eigen::Index n = M.rows();
  expect_schur_of(M, s.Q, s.T);
  const Eigen::VectorXcd values = schur_eigenvalues(s.T);
  for (Eigen::Index i = 0; i < n; ++i) {
    EXPECT_EQ(select(values(i)), i < *selected) << "position " << i << ": " << values(i);
  }
  // Same count as Eigen's eigenvalues and the complex reordering.
  const Eigen::VectorXcd reference = smc::test::ref::eigenvalues(M);
  EXPECT_EQ(*selected, std::count_if(reference.begin(), reference.end(), select));
  EXPECT_LE(eigenvalue_distance(reference, values), 1e-9 * std::max(1.0, M.norm()));
  const OrderedSchur complex = ordered_schur(M, select);
  EXPECT_EQ(complex.selected, *selected);
  if (*selected > 0 && complex.selected == *selected) {
    const Eigen::MatrixXd Q1 = s.Q.leftCols(*selected);
    const Eigen::MatrixXcd U1 = complex.U.leftCols(*selected);
    // Invariant: M Q1 = Q1 T11; same subspace as the complex ordering: (I − Q1 Q1ᵀ) U1 = 0.
    EXPECT_LE((M * Q1 - Q1 * s.T.topLeftCorner(*selected, *selected)).norm(),
              kC * n * kEps * M.norm());
    EXPECT_LE((U1 - Q1.cast<Complex>() * (Q1.transpose().cast<Complex>() * U1)).norm(), 1e-8);
  }
  return *selected;
}

TEST(ReorderRealSchur, RandomMatricesAndPredicates) {
  const std::vector<std::pair<std::string, Predicate>> predicates = {
      {"stable", [](Complex l) { return l.real() < 0.0; }},
      {"outside unit disc", [](Complex l) { return std::abs(l) > 1.0; }},
      {"real", [](Complex l) { return l.imag() == 0.0; }},
      {"all", [](Complex) { return true; }},
      {"none", [](Complex) { return false; }},
  };
  for (const int n : {1, 2, 3, 5, 8, 12, 20, 40}) {
    for (unsigned seed = 1; seed <= 4; ++seed) {
      std::mt19937 gen(seed * 31 + static_cast<unsigned>(n));
      const Eigen::MatrixXd M = randn(gen, n, n);
      for (const auto& [name, select] : predicates) {
        SCOPED_TRACE("n=" + std::to_string(n) + " seed=" + std::to_string(seed) + " " + name);
        check_reorder(M, select);
      }
    }
  }
}

TEST(ReorderRealSchur, HamiltonianStableSubspace) {
  // H = [A −B Bᵀ; −CᵀC −Aᵀ]: n stable eigenvalues, the stable subspace is a graph [I; X].
  std::mt19937 gen(8);
  for (const int n : {2, 4, 6, 10}) {
    SCOPED_TRACE("n=" + std::to_string(n));
    const Eigen::MatrixXd A = randn(gen, n, n);
    const Eigen::MatrixXd B = randn(gen, n, 2);
    const Eigen::MatrixXd C = randn(gen, n, n);
    Eigen::MatrixXd H(2 * n, 2 * n);
    H << A, -B * B.transpose(), -C.transpose() * C, -A.transpose();
    EXPECT_EQ(check_reorder(H, [](Complex l) { return l.real() < 0.0; }), n);
  }
}

TEST(ReorderRealSchur, RepeatedEigenvaluesAndTriangularInput) {
  std::mt19937 gen(13);
  const Eigen::MatrixXd U = random_orthogonal(gen, 6);
  Eigen::VectorXd d(6);
  d << 1.0, -1.0, 1.0, -1.0, 2.0, -2.0;
  const Eigen::MatrixXd M = U * d.asDiagonal() * U.transpose();
  EXPECT_EQ(check_reorder(M, [](Complex l) { return l.real() < 0.0; }), 3);

  const Eigen::MatrixXd T = quasi_triangular(
      gen, {1, 2, 1, 2, 1}, {3.0, Complex(1.0, 2.0), -1.0, Complex(-2.0, 0.5), 0.0});
  EXPECT_EQ(check_reorder(T, [](Complex l) { return l.real() < 0.0; }), 3);
  EXPECT_EQ(check_reorder(Eigen::MatrixXd::Zero(4, 4), [](Complex l) { return l.real() <= 0.0; }),
            4);
}

TEST(ReorderRealSchur, RejectsPredicatesThatSplitConjugatePairs) {
  Eigen::MatrixXd T(2, 2);
  T << 0.0, 1.0, -1.0, 0.0;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(reorder_real_schur(T, Q, [](Complex l) { return l.imag() > 0.0; }), InvalidArgument);
  Eigen::MatrixXd Qbad = Eigen::MatrixXd::Identity(2, 3);
  EXPECT_THROW(reorder_real_schur(T, Qbad, [](Complex) { return true; }), InvalidArgument);
  Eigen::MatrixXd Tbad = Eigen::MatrixXd::Identity(2, 3);
  EXPECT_THROW(reorder_real_schur(Tbad, Q, [](Complex) { return true; }), InvalidArgument);
}

}  // namespace schur_reorder_test
}  // namespace
}  // namespace smc::linalg
