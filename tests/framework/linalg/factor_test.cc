// Tests of linalg's internal factorizations (framework/linalg/src/factor.h) by their defining
// identities and against Eigen's decompositions (support/reference.h), real and complex.

#include <gtest/gtest.h>

#include <support/random.h>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include "factor.h"
#include "support/reference.h"

namespace smc::linalg::detail {
namespace {

using Complex = std::complex<double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();

Eigen::MatrixXcd crandn(std::mt19937& gen, Eigen::Index rows, Eigen::Index cols) {
  return test::randn(gen, rows, cols).cast<Complex>() +
         Complex(0.0, 1.0) * test::randn(gen, rows, cols).cast<Complex>();
}

double one_norm(const Eigen::MatrixXd& M) {
  return M.cwiseAbs().colwise().sum().maxCoeff();
}

template <typename Scalar>
void expect_qr(const DenseMatrix<Scalar>& M) {
  const Eigen::Index n = M.rows();
  const Qr<Scalar> qr = householder_qr<Scalar>(M);
  ASSERT_EQ(qr.Q.rows(), n);
  ASSERT_EQ(qr.Q.cols(), n);
  ASSERT_EQ(qr.R.rows(), n);
  ASSERT_EQ(qr.R.cols(), M.cols());
  const double tol = 20.0 * static_cast<double>(std::max<Eigen::Index>(n, 1)) * kEps;
  if (n == 0) return;  // Nothing to factor (and no entry to take a maximum of).
  EXPECT_LE((qr.Q.adjoint() * qr.Q - DenseMatrix<Scalar>::Identity(n, n)).cwiseAbs().maxCoeff(),
            tol)
      << n << "x" << M.cols();
  if (M.size() > 0) {
    EXPECT_LE((qr.Q * qr.R - M).norm(), tol * M.norm()) << n << "x" << M.cols();
  }
  for (Eigen::Index j = 0; j < M.cols(); ++j) {
    for (Eigen::Index i = j + 1; i < n; ++i) EXPECT_EQ(qr.R(i, j), Scalar(0)) << i << "," << j;
  }
}

TEST(HouseholderQr, EveryShapeIsUnitaryTimesUpperTrapezoid) {
  std::mt19937 gen(7);
  const std::pair<Eigen::Index, Eigen::Index> shapes[] = {{5, 5}, {7, 3}, {3, 7}, {1, 1},
                                                          {6, 1}, {1, 4}, {4, 0}, {0, 0}};
  for (const auto& [rows, cols] : shapes) {
    expect_qr<double>(test::randn(gen, rows, cols));
    expect_qr<Complex>(crandn(gen, rows, cols));
  }
  expect_qr<double>(Eigen::MatrixXd::Zero(4, 2));  // No reflection needed: Q = I.
}

TEST(HouseholderQr, AThinOrNoQIsTheCompleteOnesLeadingColumns) {
  std::mt19937 gen(13);
  for (const auto& [rows, cols] : {std::pair<Eigen::Index, Eigen::Index>{7, 3}, {3, 7}, {5, 5}}) {
    const Eigen::MatrixXcd M = crandn(gen, rows, cols);
    const Qr<Complex> full = householder_qr<Complex>(M);
    for (const Eigen::Index c : {Eigen::Index{0}, std::min(rows, cols), rows, rows + 4}) {
      const Qr<Complex> part = householder_qr<Complex>(M, c);
      const Eigen::Index kept = std::min(c, rows);
      ASSERT_EQ(part.Q.cols(), kept) << c;
      EXPECT_EQ(part.R, full.R) << c;
      EXPECT_EQ(part.Q, full.Q.leftCols(kept)) << c;
    }
  }
}

TEST(HouseholderQr, TrailingColumnsAreTheNullSpaceOfTheAdjoint) {
  std::mt19937 gen(11);
  // Full column rank, and rank 2 of 3 columns: the trailing n − k columns of Q are orthogonal
  // to range(M) in both. With full rank they span all of null(Mᵀ): their projector is
  // I − (projector on range(M)), a sign-free invariant, against Eigen's pivoted QR basis.
  Eigen::MatrixXd full = test::randn(gen, 6, 3);
  Eigen::MatrixXd deficient = full;
  deficient.col(2) = deficient.col(0) - 2.0 * deficient.col(1);
  for (const Eigen::MatrixXd& M : {full, deficient}) {
    const Eigen::MatrixXd tail = householder_qr<double>(M).Q.rightCols(3);
    EXPECT_LE((M.transpose() * tail).cwiseAbs().maxCoeff(), 100.0 * kEps * M.norm());
  }
  const Eigen::MatrixXd tail = householder_qr<double>(full).Q.rightCols(3);
  const Eigen::MatrixXd range = test::ref::range_basis(full);
  const Eigen::MatrixXd want = Eigen::MatrixXd::Identity(6, 6) - range * range.transpose();
  EXPECT_LE((tail * tail.transpose() - want).cwiseAbs().maxCoeff(), 100.0 * kEps);
}

TEST(Lu, SolvesInvertsAndTakesTheDeterminantOfRealAndComplexMatrices) {
  std::mt19937 gen(3);
  for (const Eigen::Index n : {1, 2, 5, 9}) {
    const Eigen::MatrixXd A = test::randn(gen, n, n);
    const Eigen::MatrixXd B = test::randn(gen, n, 3);
    const Lu<double> lu(A);
    const Eigen::MatrixXd X = lu.solve(B);
    EXPECT_LE((A * X - B).norm(), 1e3 * kEps * A.norm() * X.norm()) << n;
    const Eigen::MatrixXd inv = test::ref::inverse(A);
    EXPECT_LE((lu.inverse() - inv).norm(), 1e-10 * inv.norm()) << n;
    EXPECT_NEAR(lu.log_abs_det(), std::log(std::abs(test::ref::determinant(A))), 1e-11) << n;
    EXPECT_NEAR(lu.rcond(), 1.0 / (one_norm(A) * one_norm(inv)), 1e-10 * lu.rcond()) << n;

    const Eigen::MatrixXcd C = crandn(gen, n, n);
    const Eigen::MatrixXcd D = crandn(gen, n, 2);
    const Lu<Complex> clu(C);
    const Eigen::MatrixXcd Y = clu.solve(D);
    EXPECT_LE((C * Y - D).norm(), 1e3 * kEps * C.norm() * Y.norm()) << n;
    EXPECT_LE((clu.inverse() * C - Eigen::MatrixXcd::Identity(n, n)).norm(),
              1e3 * kEps * static_cast<double>(n) / clu.rcond())
        << n;
    // |det C|² = det of the real form [Re −Im; Im Re].
    Eigen::MatrixXd real_form(2 * n, 2 * n);
    real_form << C.real(), -C.imag(), C.imag(), C.real();
    EXPECT_NEAR(2.0 * clu.log_abs_det(), std::log(std::abs(test::ref::determinant(real_form))),
                1e-10)
        << n;
  }
}

TEST(Lu, PivotsPastAZeroLeadingEntry) {
  Eigen::MatrixXd A(3, 3);
  A << 0, 2, 1, 1, 1, 1, 3, 0, 2;
  const Eigen::VectorXd b = Eigen::Vector3d(1, 2, 3);
  const Eigen::MatrixXd x = Lu<double>(A).solve(b);
  EXPECT_LE((A * x - b).norm(), 10 * kEps * 10);
}

TEST(Lu, ASingularMatrixHasNoConditionAndMinusInfiniteLogDeterminant) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(4, 4);
  A.col(2).setZero();
  const Lu<double> lu(A);
  EXPECT_EQ(lu.log_abs_det(), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(lu.rcond(), 0.0);
  A(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(Lu<double>(A).log_abs_det()));
  // Nearly singular: the exact condition, not an estimate.
  const Eigen::MatrixXd near = Eigen::Vector2d(1.0, 1e-14).asDiagonal();
  EXPECT_NEAR(Lu<double>(near).rcond(), 1e-14, 1e-28);
}

TEST(Cholesky, SolvesSymmetricPositiveDefiniteSystemsAndRefusesTheRest) {
  std::mt19937 gen(5);
  for (const Eigen::Index n : {1, 3, 8}) {
    const Eigen::MatrixXd G = test::randn(gen, n, n);
    const Eigen::MatrixXd A = G * G.transpose() + Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd B = test::randn(gen, n, 2);
    const Cholesky chol(A);
    ASSERT_TRUE(chol.positive_definite()) << n;
    const Eigen::MatrixXd X = chol.solve(B);
    EXPECT_LE((A * X - B).norm(), 1e3 * kEps * A.norm() * X.norm()) << n;
    EXPECT_LE((X - test::ref::solve_columns(A, B)).norm(), 1e-10 * X.norm()) << n;
  }
  EXPECT_FALSE(
      Cholesky(Eigen::Vector2d(1.0, -1.0).asDiagonal().toDenseMatrix()).positive_definite());
  EXPECT_FALSE(Cholesky(Eigen::MatrixXd::Zero(2, 2)).positive_definite());
  Eigen::MatrixXd nan = Eigen::MatrixXd::Identity(2, 2);
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Cholesky(nan).positive_definite());
}

}  // namespace
}  // namespace smc::linalg::detail
