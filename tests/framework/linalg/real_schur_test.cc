// Tests of linalg::real_schur, linalg::eigenvalues and linalg::schur_eigenvalues: backward
// error, orthogonality and the standard quasi-triangular structure of T on random and hard
// matrices; eigenvalues against Eigen's EigenSolver and against spectra known by construction.
//
// Tolerances (kC = 10): ‖Q T Qᵀ − M‖_F ≤ kC n ε ‖M‖_F and ‖QᵀQ − I‖_F ≤ kC n ε; the worst
// observed over the random cases below is recorded as a test property. Eigenvalues of
// well-conditioned problems match to kEigTol = 1e-9 relative (both solvers are backward stable;
// the difference is condition number × ε); defective ones to about ε^(1/k) for Jordan blocks
// of size k.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/linalg/real_schur.h>
#include <support/random.h>
#include <support/schur_checks.h>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include "support/reference.h"

namespace smc::linalg {
namespace {
namespace real_schur_test {

using smc::test::eigenvalue_distance;
using smc::test::expect_standard_quasi_triangular;
using smc::test::orthogonality_over_n_eps;
using smc::test::randn;
using smc::test::schur_residual_over_n_eps;
using Complex = std::complex<double>;

constexpr double kC = 10.0;
constexpr double kEigTol = 1e-9;

Eigen::VectorXcd eigen_reference(const Eigen::MatrixXd& M) {
  return smc::test::ref::eigenvalues(M);
}

Eigen::MatrixXd random_orthogonal(std::mt19937& gen, int n) {
  return smc::test::ref::orthogonal_factor(randn(gen, n, n));
}

// Every check of a decomposition; returns the larger of residual and orthogonality over n ε.
double check_schur(const Eigen::MatrixXd& M, const RealSchurForm& s) {
  const Eigen::Index n = M.rows();
  EXPECT_EQ(s.T.rows(), n);
  EXPECT_EQ(s.T.cols(), n);
  EXPECT_EQ(s.Q.rows(), n);
  EXPECT_EQ(s.Q.cols(), n);
  if (s.T.rows() != n || s.Q.rows() != n || s.T.cols() != n || s.Q.cols() != n) {
    return std::numeric_limits<double>::infinity();
  }
  const double residual = schur_residual_over_n_eps(M, s.Q, s.T);
  const double orthogonality = orthogonality_over_n_eps(s.Q);
  EXPECT_LE(residual, kC);
  EXPECT_LE(orthogonality, kC);
  expect_standard_quasi_triangular(s.T);
  return std::max(residual, orthogonality);
}

// Scale of eigenvalue errors: ‖M‖_F, or 1 for the zero matrix.
double scale_of(const Eigen::MatrixXd& M) {
  return std::max(1.0, M.norm());
}

TEST(RealSchur, RandomMatrices) {
  double worst = 0.0;
  for (const int n : {1, 2, 3, 4, 5, 6, 8, 12, 20, 40, 60}) {
    for (unsigned seed = 1; seed <= 8; ++seed) {
      SCOPED_TRACE("n=" + std::to_string(n) + " seed=" + std::to_string(seed));
      std::mt19937 gen(seed * 1000 + static_cast<unsigned>(n));
      const Eigen::MatrixXd M = randn(gen, n, n);
      const RealSchurForm s = real_schur(M);
      worst = std::max(worst, check_schur(M, s));
      const Eigen::VectorXcd reference = eigen_reference(M);
      EXPECT_LE(eigenvalue_distance(reference, schur_eigenvalues(s.T)), kEigTol * scale_of(M));
      EXPECT_LE(eigenvalue_distance(reference, eigenvalues(M)), kEigTol * scale_of(M));
    }
  }
  RecordProperty("worst_error_over_n_eps", std::to_string(worst));
}

TEST(RealSchur, KnownSpectrum) {
  // M = V D V⁻¹ with D block diagonal (real eigenvalues and rotation blocks), V well conditioned.
  std::mt19937 gen(77);
  for (const int n : {3, 7, 12, 25}) {
    SCOPED_TRACE("n=" + std::to_string(n));
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXcd expected(n);
    std::uniform_real_distribution<double> re(-3.0, 3.0);
    std::uniform_real_distribution<double> im(0.2, 4.0);
    for (int i = 0; i < n;) {
      const double a = re(gen);
      if (i + 1 < n && i % 3 != 2) {
        const double b = im(gen);
        D(i, i) = D(i + 1, i + 1) = a;
        D(i, i + 1) = b;
        D(i + 1, i) = -b;
        expected(i) = Complex(a, b);
        expected(i + 1) = Complex(a, -b);
        i += 2;
      } else {
        D(i, i) = a;
        expected(i) = a;
        i += 1;
      }
    }
    const Eigen::MatrixXd V =
        random_orthogonal(gen, n) *
        (Eigen::MatrixXd::Identity(n, n) + 0.2 * randn(gen, n, n) / std::sqrt(double(n)));
    const Eigen::MatrixXd M = V * D * smc::test::ref::inverse(V);
    check_schur(M, real_schur(M));
    EXPECT_LE(eigenvalue_distance(expected, schur_eigenvalues(real_schur(M).T)), 1e-10 * M.norm());
    EXPECT_LE(eigenvalue_distance(expected, eigenvalues(M)), 1e-10 * M.norm());
  }
}

TEST(RealSchur, OneByOneAndTwoByTwo) {
  const Eigen::MatrixXd one = Eigen::MatrixXd::Constant(1, 1, -2.5);
  const RealSchurForm s1 = real_schur(one);
  check_schur(one, s1);
  EXPECT_EQ(s1.T(0, 0), -2.5);
  EXPECT_EQ(std::abs(s1.Q(0, 0)), 1.0);
  EXPECT_EQ(eigenvalues(one)(0), Complex(-2.5, 0.0));

  struct Case {
    double a, b, c, d;
    Complex l1, l2;  // exact eigenvalues
  };
  const Case cases[] = {
      {1.0, 2.0, 3.0, 4.0, Complex(2.5 + std::sqrt(33.0) / 2.0),
       Complex(2.5 - std::sqrt(33.0) / 2.0)},
      {0.0, -1.0, 1.0, 0.0, Complex(0.0, 1.0), Complex(0.0, -1.0)},  // rotation
      {1.0, 2.0, -3.0, 1.0, Complex(1.0, std::sqrt(6.0)),
       Complex(1.0, -std::sqrt(6.0))},                                        // standard
      {1.0, 0.0, 3.0, 2.0, Complex(1.0), Complex(2.0)},                       // lower triangular
      {2.0, 5.0, 0.0, -1.0, Complex(2.0), Complex(-1.0)},                     // upper triangular
      {1.0, 1.0, 1e-300, 1.0, Complex(1.0 + 1e-150), Complex(1.0 - 1e-150)},  // tiny coupling
      {0.0, 1.0, 0.0, 0.0, Complex(0.0), Complex(0.0)},                       // Jordan block
      {3.0, 1.0, -1.0, 1.0, Complex(2.0), Complex(2.0)},  // defective, not triangular
      {1.0, 3.0, -1.0, -1.0, Complex(0.0, std::sqrt(2.0)), Complex(0.0, -std::sqrt(2.0))},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::to_string(c.a) + " " + std::to_string(c.b) + " " + std::to_string(c.c) + " " +
                 std::to_string(c.d));
    Eigen::MatrixXd M(2, 2);
    M << c.a, c.b, c.c, c.d;
    const RealSchurForm s = real_schur(M);
    check_schur(M, s);
    Eigen::VectorXcd expected(2);
    expected << c.l1, c.l2;
    // A double eigenvalue with a Jordan block is determined only to about √ε.
    const double tol = c.l1 == c.l2 ? 1e-7 : 1e-14;
    EXPECT_LE(eigenvalue_distance(expected, schur_eigenvalues(s.T)), tol);
    EXPECT_LE(eigenvalue_distance(expected, eigenvalues(M)), tol);
  }
}

TEST(RealSchur, AlreadyTriangularIsLeftAlone) {
  std::mt19937 gen(3);
  Eigen::MatrixXd M = randn(gen, 6, 6).triangularView<Eigen::Upper>();
  const RealSchurForm s = real_schur(M);
  check_schur(M, s);
  // No reflector or rotation is needed: exact.
  EXPECT_EQ(s.T, M);
  EXPECT_EQ(s.Q, Eigen::MatrixXd::Identity(6, 6));
  const Eigen::VectorXcd values = eigenvalues(M);
  EXPECT_EQ(eigenvalue_distance(M.diagonal().cast<Complex>(), values), 0.0);

  // Quasi-triangular with standard 2×2 blocks is already a Schur form, too.
  Eigen::MatrixXd Tq = randn(gen, 5, 5).triangularView<Eigen::Upper>();
  Tq(1, 1) = Tq(0, 0);
  Tq(0, 1) = 2.0;
  Tq(1, 0) = -0.5;
  const RealSchurForm sq = real_schur(Tq);
  check_schur(Tq, sq);
  EXPECT_LE(eigenvalue_distance(eigen_reference(Tq), schur_eigenvalues(sq.T)), 1e-14 * Tq.norm());
}

TEST(RealSchur, ZeroMatrix) {
  const Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(5, 5);
  const RealSchurForm s = real_schur(Z);
  check_schur(Z, s);
  EXPECT_EQ(s.T, Z);
  EXPECT_EQ(eigenvalues(Z), Eigen::VectorXcd::Zero(5));
}

TEST(RealSchur, RepeatedAndDefectiveEigenvalues) {
  std::mt19937 gen(11);
  // Non-defective repeated eigenvalues in a rotated basis: computed to full accuracy.
  const Eigen::MatrixXd U = random_orthogonal(gen, 7);
  Eigen::VectorXd d(7);
  d << 2.0, 2.0, 2.0, -1.0, -1.0, 0.5, 0.5;
  const Eigen::MatrixXd M = U * d.asDiagonal() * U.transpose();
  check_schur(M, real_schur(M));
  EXPECT_LE(eigenvalue_distance(d.cast<Complex>(), eigenvalues(M)), 1e-13);
  EXPECT_LE(eigenvalue_distance(d.cast<Complex>(), schur_eigenvalues(real_schur(M).T)), 1e-13);

  // Jordan blocks J3(1) ⊕ J2(−2) in a rotated basis: ε^(1/3) and ε^(1/2) sensitivity.
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(5, 5);
  J.diagonal() << 1.0, 1.0, 1.0, -2.0, -2.0;
  J(0, 1) = J(1, 2) = J(3, 4) = 1.0;
  const Eigen::MatrixXd V = random_orthogonal(gen, 5);
  const Eigen::MatrixXd MJ = V * J * V.transpose();
  check_schur(MJ, real_schur(MJ));
  EXPECT_LE(eigenvalue_distance(J.diagonal().cast<Complex>(), eigenvalues(MJ)), 1e-4);
}

TEST(RealSchur, CyclicShiftNeedsExceptionalShifts) {
  // The cyclic permutation stalls the standard Francis shifts; its eigenvalues are the n-th
  // roots of unity.
  for (const int n : {3, 4, 6, 9}) {
    SCOPED_TRACE("n=" + std::to_string(n));
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i + 1 < n; ++i) P(i + 1, i) = 1.0;
    P(0, n - 1) = 1.0;
    check_schur(P, real_schur(P));
    Eigen::VectorXcd roots(n);
    for (int k = 0; k < n; ++k) roots(k) = std::polar(1.0, 2.0 * std::numbers::pi * k / n);
    EXPECT_LE(eigenvalue_distance(roots, eigenvalues(P)), 1e-13);
    EXPECT_LE(eigenvalue_distance(roots, schur_eigenvalues(real_schur(P).T)), 1e-13);
  }
}

TEST(RealSchur, HamiltonianWithEigenvaluesNearTheImaginaryAxis) {
  // H = [A −G; −Q −Aᵀ] for lightly damped oscillators weighted by a tiny Q: the eigenvalues are
  // ±(δ ± iω) with δ down to 1e-7, and come in pairs λ, −conj(λ).
  std::mt19937 gen(21);
  for (const double damping : {1e-2, 1e-5, 1e-7}) {
    SCOPED_TRACE("damping=" + std::to_string(damping));
    const int n = 6;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < n; k += 2) {
      const double w = 1.0 + k;
      A(k, k + 1) = w;
      A(k + 1, k) = -w;
      A(k + 1, k + 1) = -damping;
    }
    const Eigen::MatrixXd V = random_orthogonal(gen, n);
    A = V * A * V.transpose();
    const Eigen::MatrixXd B = randn(gen, n, 1);
    const Eigen::MatrixXd G = 1e-3 * B * B.transpose();
    const Eigen::MatrixXd C = randn(gen, 1, n);
    const Eigen::MatrixXd Qw = 1e-6 * C.transpose() * C;
    Eigen::MatrixXd H(2 * n, 2 * n);
    H << A, -G, -Qw, -A.transpose();
    const RealSchurForm s = real_schur(H);
    check_schur(H, s);
    const Eigen::VectorXcd values = schur_eigenvalues(s.T);
    EXPECT_LE(eigenvalue_distance(eigen_reference(H), values), kEigTol * H.norm());
    EXPECT_LE(eigenvalue_distance(eigen_reference(H), eigenvalues(H)), kEigTol * H.norm());
    // Hamiltonian symmetry: the reflected spectrum −conj(λ) is the same multiset.
    EXPECT_LE(eigenvalue_distance(values, -values.conjugate()), kEigTol * H.norm());
    int stable = 0;
    for (const Complex& l : values) stable += l.real() < 0.0 ? 1 : 0;
    EXPECT_EQ(stable, n);
  }
}

TEST(RealSchur, ExtremeScales) {
  // Backward error is relative: the same matrix scaled by 1e±150 and graded by a diagonal
  // similarity.
  std::mt19937 gen(5);
  const Eigen::MatrixXd M = randn(gen, 8, 8);
  for (const double scale : {1e-150, 1e150}) {
    SCOPED_TRACE("scale=" + std::to_string(scale));
    const Eigen::MatrixXd S = scale * M;
    check_schur(S, real_schur(S));
    EXPECT_LE(eigenvalue_distance(eigen_reference(M) * scale, eigenvalues(S)),
              kEigTol * M.norm() * scale);
  }
  Eigen::VectorXd grade(8);
  for (int i = 0; i < 8; ++i) grade(i) = std::pow(10.0, i - 4);
  const Eigen::MatrixXd graded = grade.asDiagonal() * M * grade.cwiseInverse().asDiagonal();
  check_schur(graded, real_schur(graded));
}

TEST(RealSchur, EmptyAndBadInput) {
  const RealSchurForm e = real_schur(Eigen::MatrixXd(0, 0));
  EXPECT_EQ(e.T.size(), 0);
  EXPECT_EQ(e.Q.size(), 0);
  EXPECT_EQ(eigenvalues(Eigen::MatrixXd(0, 0)).size(), 0);
  EXPECT_EQ(schur_eigenvalues(Eigen::MatrixXd(0, 0)).size(), 0);

  EXPECT_THROW(real_schur(Eigen::MatrixXd::Ones(2, 3)), InvalidArgument);
  EXPECT_THROW(eigenvalues(Eigen::MatrixXd::Ones(3, 2)), InvalidArgument);
  EXPECT_THROW(schur_eigenvalues(Eigen::MatrixXd::Ones(3, 2)), InvalidArgument);
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(3, 3);
  M(2, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(real_schur(M), InvalidArgument);
  const Eigen::VectorXcd nan_values = eigenvalues(M);
  ASSERT_EQ(nan_values.size(), 3);
  for (const Complex& l : nan_values) EXPECT_TRUE(std::isnan(l.real()));
  M(2, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(real_schur(M), InvalidArgument);
}

}  // namespace real_schur_test
}  // namespace
}  // namespace smc::linalg
