// Tests of linalg::lyap and linalg::sylvester (Bartels-Stewart) by residuals, a Kronecker-product
// oracle, closed forms for diagonal matrices, and the documented errors.
//
// Tolerance: the normalized residuals
//   lyap:      ‖A X + X Aᵀ + Q‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F)
//   sylvester: ‖A X + X B − C‖_F / ((‖A‖_F + ‖B‖_F)‖X‖_F + ‖C‖_F)
// recomputed here, must be ≤ kResidualC · n · ε with kResidualC = 1. Worst observed over a
// sweep of about 5000 random Hurwitz cases (n ≤ 20): 0.68 n ε (lyap, n = 3) and 0.55 n ε
// (sylvester); the worst of the cases below is reported as "worst_residual_over_n_eps".

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/linalg/lyap.h>
#include <support/expect.h>
#include <support/random.h>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include "support/reference.h"

namespace smc::linalg {
namespace {
namespace lyap_test {

using smc::test::message_of;
using smc::test::randn;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kResidualC = 1.0;

// Random Hurwitz matrix: a non-normal random matrix shifted so max Re λ = −margin.
Eigen::MatrixXd random_hurwitz(std::mt19937& gen, Eigen::Index n, double margin = 0.5) {
  Eigen::MatrixXd A = randn(gen, n, n) / std::sqrt(static_cast<double>(n));
  const double shift = smc::test::ref::eigenvalues(A).real().maxCoeff() + margin;
  A -= shift * Eigen::MatrixXd::Identity(n, n);
  return A;
}

Eigen::MatrixXd kron(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q) {
  Eigen::MatrixXd K(P.rows() * Q.rows(), P.cols() * Q.cols());
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    for (Eigen::Index j = 0; j < P.cols(); ++j) {
      K.block(i * Q.rows(), j * Q.cols(), Q.rows(), Q.cols()) = P(i, j) * Q;
    }
  }
  return K;
}

Eigen::VectorXd vec(const Eigen::MatrixXd& M) {
  return Eigen::Map<const Eigen::VectorXd>(M.data(), M.size());
}

Eigen::MatrixXd unvec(const Eigen::VectorXd& v, Eigen::Index rows, Eigen::Index cols) {
  return Eigen::Map<const Eigen::MatrixXd>(v.data(), rows, cols);
}

// Oracle: (I ⊗ A + A ⊗ I) vec X = −vec Q.
Eigen::MatrixXd lyap_by_kronecker(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd op = kron(I, A) + kron(A, I);
  return unvec(test::ref::solve(op, -vec(Q)), n, n);
}

// Oracle: (I ⊗ A + Bᵀ ⊗ I) vec X = vec C.
Eigen::MatrixXd sylvester_by_kronecker(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                       const Eigen::MatrixXd& C) {
  const Eigen::MatrixXd op = kron(Eigen::MatrixXd::Identity(B.rows(), B.rows()), A) +
                             kron(B.transpose(), Eigen::MatrixXd::Identity(A.rows(), A.rows()));
  return unvec(test::ref::solve(op, vec(C)), A.rows(), B.rows());
}

double lyap_res(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& X) {
  return (A * X + X * A.transpose() + Q).norm() / (2.0 * A.norm() * X.norm() + Q.norm());
}

double sylvester_res(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                     const Eigen::MatrixXd& X) {
  return (A * X + X * B - C).norm() / ((A.norm() + B.norm()) * X.norm() + C.norm());
}

double min_eig(const Eigen::MatrixXd& S) {
  return smc::test::ref::symmetric_eigenvalues(S).minCoeff();
}

TEST(Lyap, RandomHurwitzResidualSymmetryAndDefiniteness) {
  std::mt19937 gen(7);
  double worst = 0.0;
  for (const int n : {1, 2, 3, 5, 8, 13, 21, 34, 60}) {
    SCOPED_TRACE("n=" + std::to_string(n));
    const double nd = n;
    const Eigen::MatrixXd A = random_hurwitz(gen, n);
    const Eigen::MatrixXd C = randn(gen, n, n);
    const Eigen::MatrixXd Q = C * C.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd X = lyap(A, Q);
    ASSERT_EQ(X.rows(), n);
    ASSERT_EQ(X.cols(), n);
    const double r = lyap_res(A, Q, X);
    EXPECT_LE(r, kResidualC * nd * kEps);
    worst = std::max(worst, r / (nd * kEps));
    EXPECT_NEAR(lyap_residual(A, Q, X), r, nd * kEps);
    // Symmetric Q gives a symmetric X; Hurwitz A and Q ≻ 0 give X ≻ 0.
    EXPECT_LE((X - X.transpose()).norm(), nd * kEps * X.norm());
    EXPECT_GT(min_eig(X), 0.0);

    // A non-symmetric right-hand side.
    const Eigen::MatrixXd Qn = randn(gen, n, n);
    const Eigen::MatrixXd Xn = lyap(A, Qn);
    const double rn = lyap_res(A, Qn, Xn);
    EXPECT_LE(rn, kResidualC * nd * kEps);
    worst = std::max(worst, rn / (nd * kEps));
  }
  RecordProperty("worst_residual_over_n_eps", std::to_string(worst));
}

TEST(Lyap, MatchesKroneckerOracleForSmallSizes) {
  std::mt19937 gen(11);
  for (const int n : {1, 2, 3, 4, 6}) {
    for (int trial = 0; trial < 5; ++trial) {
      SCOPED_TRACE("n=" + std::to_string(n) + " trial=" + std::to_string(trial));
      // Not necessarily Hurwitz: any A without λi + λj = 0 has a unique solution.
      const Eigen::MatrixXd A = randn(gen, n, n);
      const Eigen::MatrixXd Q = randn(gen, n, n);
      const Eigen::MatrixXd X = lyap(A, Q);
      const Eigen::MatrixXd oracle = lyap_by_kronecker(A, Q);
      // The oracle's own accuracy is limited by the conditioning of the Kronecker operator.
      const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
      const Eigen::VectorXd sv =
          test::ref::singular_values(Eigen::MatrixXd(kron(I, A) + kron(A, I)));
      const double cond = sv(0) / sv.tail(1)(0);
      EXPECT_LE((X - oracle).norm(), 100.0 * cond * kEps * oracle.norm());
    }
  }
}

TEST(Lyap, TwoByTwoWithComplexEigenvalues) {
  // A = [[a, b], [−b, a]], eigenvalues a ± ib.
  Eigen::MatrixXd A(2, 2);
  A << -0.3, 2.0, -2.0, -0.3;
  Eigen::MatrixXd Q(2, 2);
  Q << 1.0, 0.2, 0.2, 3.0;
  const Eigen::MatrixXd X = lyap(A, Q);
  EXPECT_LE((X - lyap_by_kronecker(A, Q)).norm(), 1e-13 * X.norm());
  EXPECT_LE(lyap_res(A, Q, X), 2.0 * kEps);
}

TEST(Lyap, ResidualRefusesMismatchedSizes) {
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW((void)lyap_residual(I2, I2, Eigen::MatrixXd::Identity(3, 3)), InvalidArgument);
  EXPECT_THROW((void)lyap_residual(I2, Eigen::MatrixXd::Identity(3, 3), I2), InvalidArgument);
  EXPECT_THROW((void)lyap_residual(Eigen::MatrixXd::Ones(2, 3), I2, I2), InvalidArgument);
  EXPECT_EQ(lyap_residual(-I2, 2.0 * I2, I2), 0.0);  // -X - X + 2I = 0 at X = I.
}

TEST(Lyap, DiagonalClosedForm) {
  // A = diag(λ): X_ij = −Q_ij / (λ_i + λ_j), also for an anti-stable A.
  std::mt19937 gen(3);
  const Eigen::VectorXd stable = (Eigen::VectorXd(4) << -1.0, -0.25, -3.0, -7.5).finished();
  const Eigen::VectorXd anti = (Eigen::VectorXd(4) << 1.0, 2.0, 0.5, 4.0).finished();
  for (const Eigen::VectorXd& lambda : {stable, anti}) {
    const Eigen::MatrixXd A = lambda.asDiagonal();
    const Eigen::MatrixXd Q = randn(gen, 4, 4);
    const Eigen::MatrixXd X = lyap(A, Q);
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        const double expected = -Q(i, j) / (lambda(i) + lambda(j));
        EXPECT_NEAR(X(i, j), expected, 4.0 * kEps * std::abs(expected) + 1e-300);
      }
    }
  }
}

TEST(Lyap, P1OfDiagonalLambda3StarClosedForm) {
  // The paper's P1 Λ3* + Λ3*ᵀ P1 + I = 0 as lyap(Λ3*ᵀ, I): P1 = diag(−1/(2 λ_i)).
  const Eigen::Vector3d lambda(-2.5, -0.5, -10.0);
  const Eigen::MatrixXd L = lambda.asDiagonal();
  const Eigen::MatrixXd P1 = lyap(L.transpose(), Eigen::MatrixXd::Identity(3, 3));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(P1(i, i), -1.0 / (2.0 * lambda(i)), kEps * std::abs(1.0 / lambda(i)));
    for (int j = 0; j < 3; ++j) {
      if (j != i) {
        EXPECT_NEAR(P1(i, j), 0.0, kEps);
      }
    }
  }
  const Eigen::MatrixXd eq = P1 * L + L.transpose() * P1 + Eigen::MatrixXd::Identity(3, 3);
  EXPECT_LE(eq.norm(), 4.0 * kEps);
}

TEST(Lyap, FullLambda3StarGivesSymmetricDefiniteP1) {
  Eigen::MatrixXd L(2, 2);
  L << -1.0, 4.0, -0.5, -2.0;  // Hurwitz (trace < 0, det > 0), not normal
  const Eigen::MatrixXd P1 = lyap(L.transpose(), Eigen::MatrixXd::Identity(2, 2));
  const Eigen::MatrixXd eq = P1 * L + L.transpose() * P1 + Eigen::MatrixXd::Identity(2, 2);
  EXPECT_LE(eq.norm(), 10.0 * kEps * P1.norm() * L.norm());
  EXPECT_NEAR(P1(0, 1), P1(1, 0), kEps * P1.norm());
  EXPECT_GT(min_eig(P1), 0.0);
  EXPECT_LE((P1 - lyap_by_kronecker(L.transpose(), Eigen::MatrixXd::Identity(2, 2))).norm(),
            1e-13 * P1.norm());
}

TEST(Lyap, SingularWhenEigenvaluesSumToZero) {
  Eigen::MatrixXd saddle(2, 2);
  saddle << 1.0, 0.0, 0.0, -1.0;  // λ and −λ
  Eigen::MatrixXd rotated_saddle(2, 2);
  rotated_saddle << 0.0, 1.0, 1.0, 0.0;  // eigenvalues ±1, not diagonal
  Eigen::MatrixXd oscillator(2, 2);
  oscillator << 0.0, 1.0, -1.0, 0.0;  // ±i
  Eigen::MatrixXd integrator(2, 2);
  integrator << -1.0, 0.0, 0.0, 0.0;  // λ = 0: 0 + 0 = 0
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  for (const Eigen::MatrixXd& A : {saddle, rotated_saddle, oscillator, integrator}) {
    SCOPED_TRACE(::testing::Message() << "A =\n" << A);
    EXPECT_THROW(lyap(A, Q), DesignError);
    const std::string msg = message_of([&] { lyap(A, Q); });
    EXPECT_NE(msg.find("singular"), std::string::npos) << msg;
    EXPECT_NE(msg.find("lyap"), std::string::npos) << msg;
  }
}

TEST(Lyap, SizeAndFiniteness) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW(lyap(Eigen::MatrixXd::Ones(3, 2), Q), InvalidArgument);
  EXPECT_THROW(lyap(A, Eigen::MatrixXd::Identity(2, 2)), InvalidArgument);
  EXPECT_THROW(lyap(A, Eigen::MatrixXd::Ones(3, 2)), InvalidArgument);
  const std::string msg = message_of([&] { lyap(A, Eigen::MatrixXd::Identity(2, 2)); });
  EXPECT_NE(msg.find("Q must be 3x3"), std::string::npos) << msg;
  const std::string amsg = message_of([&] { lyap(Eigen::MatrixXd::Ones(3, 2), Q); });
  EXPECT_NE(amsg.find("A must be square, got 3x2"), std::string::npos) << amsg;
  Eigen::MatrixXd An = A;
  An(1, 2) = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd Qi = Q;
  Qi(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(lyap(An, Q), InvalidArgument);
  EXPECT_THROW(lyap(A, Qi), InvalidArgument);
  const std::string nmsg = message_of([&] { lyap(An, Q); });
  EXPECT_NE(nmsg.find("NaN"), std::string::npos) << nmsg;
}

TEST(Sylvester, RandomResidualRectangular) {
  std::mt19937 gen(19);
  double worst = 0.0;
  const int sizes[][2] = {{1, 1}, {2, 3}, {5, 2}, {8, 8}, {20, 7}, {33, 45}, {60, 60}, {60, 6}};
  for (const auto& size : sizes) {
    const int n = size[0], p = size[1];
    SCOPED_TRACE("n=" + std::to_string(n) + " p=" + std::to_string(p));
    // A Hurwitz, B Hurwitz: λ(A) + μ(B) < 0, never zero.
    const Eigen::MatrixXd A = random_hurwitz(gen, n);
    const Eigen::MatrixXd B = random_hurwitz(gen, p);
    const Eigen::MatrixXd C = randn(gen, n, p);
    const Eigen::MatrixXd X = sylvester(A, B, C);
    ASSERT_EQ(X.rows(), n);
    ASSERT_EQ(X.cols(), p);
    const double nd = std::max(n, p);
    const double r = sylvester_res(A, B, C, X);
    EXPECT_LE(r, kResidualC * nd * kEps);
    worst = std::max(worst, r / (nd * kEps));
  }
  RecordProperty("worst_residual_over_n_eps", std::to_string(worst));
}

TEST(Sylvester, MatchesKroneckerOracle) {
  std::mt19937 gen(23);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 1 + trial % 4, p = 1 + (trial * 3) % 5;
    SCOPED_TRACE("n=" + std::to_string(n) + " p=" + std::to_string(p));
    // General (non-Hurwitz) A and B; generically λ + μ ≠ 0.
    const Eigen::MatrixXd A = randn(gen, n, n);
    const Eigen::MatrixXd B = randn(gen, p, p);
    const Eigen::MatrixXd C = randn(gen, n, p);
    const Eigen::MatrixXd X = sylvester(A, B, C);
    const Eigen::MatrixXd op = kron(Eigen::MatrixXd::Identity(p, p), A) +
                               kron(B.transpose(), Eigen::MatrixXd::Identity(n, n));
    const Eigen::VectorXd sv = test::ref::singular_values(op);
    const double cond = sv(0) / sv.tail(1)(0);
    const Eigen::MatrixXd oracle = sylvester_by_kronecker(A, B, C);
    EXPECT_LE((X - oracle).norm(), 100.0 * cond * kEps * oracle.norm());
  }
}

TEST(Sylvester, LyapIsTheSpecialCaseBEqualsAT) {
  std::mt19937 gen(5);
  const Eigen::MatrixXd A = random_hurwitz(gen, 6);
  const Eigen::MatrixXd Q = randn(gen, 6, 6);
  const Eigen::MatrixXd X1 = lyap(A, Q);
  const Eigen::MatrixXd X2 = sylvester(A, A.transpose(), -Q);
  EXPECT_LE((X1 - X2).norm(), 100.0 * kEps * X1.norm());
}

TEST(Sylvester, DiagonalClosedForm) {
  // A = diag(a), B = diag(b): X_ij = C_ij / (a_i + b_j).
  const Eigen::Vector3d a(1.0, -2.0, 3.5);
  const Eigen::Vector2d b(0.5, 4.0);
  Eigen::MatrixXd C(3, 2);
  C << 1.0, -2.0, 3.0, 0.5, -1.5, 2.0;
  const Eigen::MatrixXd X = sylvester(a.asDiagonal(), b.asDiagonal(), C);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 2; ++j) {
      const double expected = C(i, j) / (a(i) + b(j));
      EXPECT_NEAR(X(i, j), expected, 4.0 * kEps * std::abs(expected));
    }
  }
}

TEST(Sylvester, SingularWhenSpectraOfAAndMinusBMeet) {
  const Eigen::Vector2d a(1.0, 3.0);
  const Eigen::Vector2d b(-3.0, 5.0);  // 3 + (−3) = 0
  EXPECT_THROW(sylvester(a.asDiagonal(), b.asDiagonal(), Eigen::MatrixXd::Ones(2, 2)), DesignError);
  const std::string msg = message_of([&] {
    sylvester(Eigen::MatrixXd::Constant(1, 1, 2.0), Eigen::MatrixXd::Constant(1, 1, -2.0),
              Eigen::MatrixXd::Ones(1, 1));
  });
  EXPECT_NE(msg.find("sylvester"), std::string::npos) << msg;
  EXPECT_NE(msg.find("singular"), std::string::npos) << msg;
}

TEST(Sylvester, SizeAndFiniteness) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd B = -Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd C = Eigen::MatrixXd::Ones(3, 2);
  EXPECT_NO_THROW(sylvester(A, B, C));
  EXPECT_THROW(sylvester(Eigen::MatrixXd::Ones(3, 2), B, C), InvalidArgument);
  EXPECT_THROW(sylvester(A, Eigen::MatrixXd::Ones(2, 3), C), InvalidArgument);
  EXPECT_THROW(sylvester(A, B, Eigen::MatrixXd::Ones(2, 3)), InvalidArgument);
  EXPECT_THROW(sylvester(A, B, Eigen::MatrixXd::Ones(3, 3)), InvalidArgument);
  const std::string msg = message_of([&] { sylvester(A, B, Eigen::MatrixXd::Ones(2, 3)); });
  EXPECT_NE(msg.find("C must be finite and 3x2"), std::string::npos) << msg;
  Eigen::MatrixXd Cn = C;
  Cn(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(sylvester(A, B, Cn), InvalidArgument);
  Eigen::MatrixXd Bn = B;
  Bn(0, 0) = -std::numeric_limits<double>::infinity();
  EXPECT_THROW(sylvester(A, Bn, C), InvalidArgument);
}

}  // namespace lyap_test
}  // namespace
}  // namespace smc::linalg
