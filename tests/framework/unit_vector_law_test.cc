// Tests of smc::unit_vector_law on systems built in regular form from known blocks and a random
// orthogonal T, by the identities of the paper's Eqs. 15-20:
//   G (A + B L) = Λ3* G,  M = P1 G,  N = −B2⁻¹ M,  P1 Λ3* + Λ3*ᵀ P1 + I = 0,
//   eig(A + B L) = eig(A11 − A12 K) ∪ eig(Λ3*).
//
// Tolerance: the relative residual of each identity ≤ kC · n · ε with kC = 2. The worst observed
// over these cases run with 40 different seeds (880 laws, n ≤ 60) was 0.58 · n · ε, for
// G (A + B L) = Λ3* G; this seed's worst values are reported as test properties.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/unit_vector_law.h>
#include <smc/linalg/regular_form.h>
#include <support/expect.h>
#include <support/random.h>
#include <algorithm>
#include <complex>
#include <limits>
#include <random>
#include <string>
#include <vector>
#include "support/reference.h"

namespace smc {
namespace {
namespace unit_vector_law_test {

using smc::test::message_of;
using smc::test::randn;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kC = 2.0;

struct Built {
  linalg::RegularForm rf;
  Eigen::MatrixXd A, B, K;
};

// A = Tᵀ [A11 A12; A21 A22] T and B = Tᵀ [0; B2] for a random orthogonal T, so rf (filled in
// directly) is a regular form of (A, B) by construction.
Built build(std::mt19937& gen, int n, int m) {
  const int r = n - m;
  Built b;
  linalg::RegularForm& rf = b.rf;
  rf.T = smc::test::ref::orthogonal_factor(randn(gen, n, n));
  rf.A11 = randn(gen, r, r);
  rf.A12 = randn(gen, r, m);
  rf.A21 = randn(gen, m, r);
  rf.A22 = randn(gen, m, m);
  rf.B2 = randn(gen, m, m).triangularView<Eigen::Upper>();
  for (int i = 0; i < m; ++i) rf.B2(i, i) = (i % 2 ? -1.0 : 1.0) * (1.0 + std::abs(rf.B2(i, i)));
  Eigen::MatrixXd blocks(n, n);
  blocks << rf.A11, rf.A12, rf.A21, rf.A22;
  b.A = rf.T.transpose() * blocks * rf.T;
  Eigen::MatrixXd B0 = Eigen::MatrixXd::Zero(n, m);
  B0.bottomRows(m) = rf.B2;
  b.B = rf.T.transpose() * B0;
  b.K = randn(gen, m, r);
  return b;
}

Eigen::MatrixXd surface_G(const linalg::RegularForm& rf, const Eigen::MatrixXd& K) {
  const Eigen::Index m = rf.m();
  Eigen::MatrixXd KI(m, rf.n());
  KI << K, Eigen::MatrixXd::Identity(m, m);
  return KI * rf.T;
}

// Random m×m Hurwitz matrix, not diagonal, not normal.
Eigen::MatrixXd random_hurwitz(std::mt19937& gen, int m) {
  Eigen::MatrixXd L = randn(gen, m, m);
  const double shift = smc::test::ref::eigenvalues(L).real().maxCoeff() + 0.5;
  return L - shift * Eigen::MatrixXd::Identity(m, m);
}

double multiset_distance(std::vector<std::complex<double>> a, std::vector<std::complex<double>> b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (const auto& x : a) {
    auto best = std::min_element(b.begin(), b.end(), [&](const auto& p, const auto& q) {
      return std::abs(p - x) < std::abs(q - x);
    });
    worst = std::max(worst, std::abs(*best - x));
    b.erase(best);
  }
  return worst;
}

std::vector<std::complex<double>> eig(const Eigen::MatrixXd& M) {
  const Eigen::VectorXcd e = smc::test::ref::eigenvalues(M);
  return std::vector<std::complex<double>>(e.data(), e.data() + e.size());
}

struct Worst {
  double reaching = 0, m_identity = 0, n_identity = 0, lyapunov = 0;
};

void check_law(const Built& b, const Eigen::MatrixXd& Lambda3_star, Worst& worst) {
  const linalg::RegularForm& rf = b.rf;
  const Eigen::Index n = rf.n();
  const Eigen::Index m = rf.m();
  const double nd = static_cast<double>(n);
  const UnitVectorGains g = unit_vector_law(rf, b.K, Lambda3_star);
  ASSERT_EQ(g.L.rows(), m);
  ASSERT_EQ(g.L.cols(), n);
  ASSERT_EQ(g.M.rows(), m);
  ASSERT_EQ(g.M.cols(), n);
  ASSERT_EQ(g.N.rows(), m);
  ASSERT_EQ(g.N.cols(), n);
  ASSERT_EQ(g.P1.rows(), m);
  ASSERT_EQ(g.P1.cols(), m);
  const Eigen::MatrixXd G = surface_G(rf, b.K);

  // The linear part makes ṡ = Λ3* s: G (A + B L) = Λ3* G.
  const Eigen::MatrixXd BL = b.B * g.L;
  const double reach =
      (G * (b.A + BL) - Lambda3_star * G).norm() / (G.norm() * (b.A.norm() + BL.norm()));
  EXPECT_LE(reach, kC * nd * kEps);
  worst.reaching = std::max(worst.reaching, reach / (nd * kEps));
  EXPECT_NEAR(reaching_identity_residual(b.A, b.B, G, g.L, Lambda3_star), reach, nd * kEps);

  // M = P1 G.
  const double mid = (g.M - g.P1 * G).norm() / (g.P1.norm() * G.norm());
  EXPECT_LE(mid, kC * nd * kEps);
  worst.m_identity = std::max(worst.m_identity, mid / (nd * kEps));

  // N = −B2⁻¹ M, checked without inverting: B2 N + M = 0.
  const double nid = (rf.B2 * g.N + g.M).norm() / (rf.B2.norm() * g.N.norm() + g.M.norm());
  EXPECT_LE(nid, kC * nd * kEps);
  worst.n_identity = std::max(worst.n_identity, nid / (nd * kEps));
  // Hence G B N = −M: the unit-vector term drives s along −P1 s.
  EXPECT_LE((G * b.B * g.N + g.M).norm(), kC * nd * kEps * (G.norm() * b.B.norm() * g.N.norm()));

  // P1 solves its Lyapunov equation, symmetric positive definite.
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
  const Eigen::MatrixXd lyap_eq = g.P1 * Lambda3_star + Lambda3_star.transpose() * g.P1 + I;
  const double lres = lyap_eq.norm() /
                      (2.0 * g.P1.norm() * Lambda3_star.norm() + std::sqrt(static_cast<double>(m)));
  EXPECT_LE(lres, kC * nd * kEps);
  worst.lyapunov = std::max(worst.lyapunov, lres / (nd * kEps));
  EXPECT_LE((g.P1 - g.P1.transpose()).norm(), nd * kEps * g.P1.norm());
  EXPECT_GT(smc::test::ref::symmetric_eigenvalues(g.P1).minCoeff(), 0.0);
  EXPECT_LE(g.lyapunov_residual, kC * nd * kEps);

  // Documented intermediate quantities.
  EXPECT_LE((g.Lambda1 - (rf.A11 - rf.A12 * b.K)).norm(), nd * kEps * (1 + g.Lambda1.norm()));
  EXPECT_LE((g.Lambda3 - (b.K * rf.A12 + rf.A22)).norm(), nd * kEps * (1 + g.Lambda3.norm()));
  EXPECT_LE((g.Lambda3_star - Lambda3_star).norm(), 0.0);
}

TEST(UnitVectorLaw, IdentitiesOnRandomRegularForms) {
  std::mt19937 gen(77);
  Worst worst;
  const int sizes[][2] = {{2, 1},  {3, 1},  {4, 2},  {5, 2},  {8, 3}, {12, 4},
                          {20, 6}, {30, 2}, {45, 5}, {60, 1}, {60, 6}};
  for (const auto& size : sizes) {
    const int n = size[0], m = size[1];
    SCOPED_TRACE("n=" + std::to_string(n) + " m=" + std::to_string(m));
    const Built b = build(gen, n, m);
    // Diagonal Λ3*, one eigenvalue per sliding variable.
    Eigen::VectorXd d(m);
    for (int i = 0; i < m; ++i) d(i) = -0.5 - i;
    check_law(b, d.asDiagonal().toDenseMatrix(), worst);
    // Full, non-normal Hurwitz Λ3*.
    check_law(b, random_hurwitz(gen, m), worst);
  }
  RecordProperty("worst_reaching_over_n_eps", std::to_string(worst.reaching));
  RecordProperty("worst_M_over_n_eps", std::to_string(worst.m_identity));
  RecordProperty("worst_N_over_n_eps", std::to_string(worst.n_identity));
  RecordProperty("worst_lyapunov_over_n_eps", std::to_string(worst.lyapunov));
}

TEST(UnitVectorLaw, ClosedLoopPolesAreSlidingPolesAndLambda3Star) {
  // In the coordinates z = [q1; s], A + B L is block triangular [Λ1 A12; 0 Λ3*].
  std::mt19937 gen(13);
  const int sizes[][2] = {{3, 1}, {5, 2}, {7, 3}};
  for (const auto& size : sizes) {
    const int n = size[0], m = size[1];
    SCOPED_TRACE("n=" + std::to_string(n) + " m=" + std::to_string(m));
    const Built b = build(gen, n, m);
    const Eigen::MatrixXd Lambda3_star = random_hurwitz(gen, m);
    const UnitVectorGains g = unit_vector_law(b.rf, b.K, Lambda3_star);
    std::vector<std::complex<double>> expected = eig(b.rf.A11 - b.rf.A12 * b.K);
    for (const auto& l : eig(Lambda3_star)) expected.push_back(l);
    const Eigen::MatrixXd closed = b.A + b.B * g.L;
    EXPECT_LE(multiset_distance(expected, eig(closed)), 1e-8 * closed.norm());
  }
}

TEST(UnitVectorLaw, DiagonalLambda3StarGivesClosedFormP1) {
  std::mt19937 gen(21);
  const Built b = build(gen, 6, 3);
  const Eigen::Vector3d d(-2.5, -0.5, -4.0);
  const UnitVectorGains g = unit_vector_law(b.rf, b.K, d.asDiagonal().toDenseMatrix());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(g.P1(i, i), -1.0 / (2.0 * d(i)), 2 * kEps / std::abs(d(i)));
    for (int j = 0; j < 3; ++j) {
      if (j != i) {
        EXPECT_NEAR(g.P1(i, j), 0.0, kEps);
      }
    }
  }
  // With P1 diagonal, row i of M is P1_ii times row i of G.
  const Eigen::MatrixXd G = surface_G(b.rf, b.K);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE((g.M.row(i) + G.row(i) / (2.0 * d(i))).norm(), 10 * kEps * G.row(i).norm());
  }
}

TEST(UnitVectorLaw, WorksWithTheComputedRegularForm) {
  // The same identities with rf from linalg::regular_form of a plain (A, B).
  std::mt19937 gen(3);
  Worst worst;
  for (const int n : {4, 9, 25}) {
    const int m = 1 + n % 3;
    SCOPED_TRACE("n=" + std::to_string(n));
    Built b;
    b.A = randn(gen, n, n);
    b.B = randn(gen, n, m);
    b.rf = linalg::regular_form(b.A, b.B);
    b.K = randn(gen, m, n - m);
    check_law(b, random_hurwitz(gen, m), worst);
  }
}

TEST(UnitVectorLaw, NonHurwitzLambda3StarThrowsWithEigenvalues) {
  std::mt19937 gen(1);
  const Built b = build(gen, 4, 2);
  const Eigen::MatrixXd unstable = Eigen::Vector2d(-1.0, 0.75).asDiagonal();
  EXPECT_THROW(unit_vector_law(b.rf, b.K, unstable), ParameterError);
  const std::string msg = message_of([&] { unit_vector_law(b.rf, b.K, unstable); });
  EXPECT_NE(msg.find("Hurwitz"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0.75"), std::string::npos) << msg;

  // Negative diagonal but eigenvalues −1 ± 1.25 = 0.25, −2.25.
  Eigen::MatrixXd full(2, 2);
  full << -1.0, 1.25, 1.25, -1.0;
  EXPECT_THROW(unit_vector_law(b.rf, b.K, full), ParameterError);
  const std::string fmsg = message_of([&] { unit_vector_law(b.rf, b.K, full); });
  EXPECT_NE(fmsg.find("0.25"), std::string::npos) << fmsg;
  EXPECT_NE(fmsg.find("-2.25"), std::string::npos) << fmsg;

  // On the axis: a zero eigenvalue and a pure oscillation.
  EXPECT_THROW(unit_vector_law(b.rf, b.K, Eigen::Vector2d(-1.0, 0.0).asDiagonal().toDenseMatrix()),
               ParameterError);
  Eigen::MatrixXd osc(2, 2);
  osc << 0.0, 1.0, -1.0, 0.0;
  EXPECT_THROW(unit_vector_law(b.rf, b.K, osc), ParameterError);
}

TEST(UnitVectorLaw, WrongSizesAndNonFinite) {
  std::mt19937 gen(2);
  const Built b = build(gen, 5, 2);
  const Eigen::MatrixXd L3 = -Eigen::MatrixXd::Identity(2, 2);
  EXPECT_NO_THROW(unit_vector_law(b.rf, b.K, L3));
  EXPECT_THROW(unit_vector_law(b.rf, Eigen::MatrixXd::Ones(2, 2), L3), InvalidArgument);
  EXPECT_THROW(unit_vector_law(b.rf, Eigen::MatrixXd::Ones(3, 3), L3), InvalidArgument);
  EXPECT_THROW(unit_vector_law(b.rf, b.K, -Eigen::MatrixXd::Identity(3, 3)), InvalidArgument);
  EXPECT_THROW(unit_vector_law(b.rf, b.K, -Eigen::MatrixXd::Ones(2, 1)), InvalidArgument);
  const std::string msg =
      message_of([&] { unit_vector_law(b.rf, b.K, -Eigen::MatrixXd::Identity(3, 3)); });
  EXPECT_NE(msg.find("2x2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got 3x3"), std::string::npos) << msg;
  const std::string kmsg =
      message_of([&] { unit_vector_law(b.rf, Eigen::MatrixXd::Ones(2, 2), L3); });
  EXPECT_NE(kmsg.find("2x3"), std::string::npos) << kmsg;
  Eigen::MatrixXd Kn = b.K;
  Kn(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(unit_vector_law(b.rf, Kn, L3), InvalidArgument);
  Eigen::MatrixXd L3n = L3;
  L3n(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(unit_vector_law(b.rf, b.K, L3n), InvalidArgument);
}

}  // namespace unit_vector_law_test
}  // namespace
}  // namespace smc
