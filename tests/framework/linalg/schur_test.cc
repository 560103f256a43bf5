// Tests of linalg::ordered_schur and linalg::sorted_by_real_part on matrices with a known
// spectrum (M = V D V⁻¹ with D block diagonal, real eigenvalues and 2×2 rotation blocks).
//
// Tolerances (kC = 10): ‖M − U S Uᴴ‖_F ≤ kC n ε ‖M‖_F, ‖UᴴU − I‖_F ≤ kC n ε, entries of S below
// the diagonal ≤ kC n ε ‖M‖_F (worst observed over 30 seeds × 9 sizes, n ≤ 60: 3.5 n ε);
// eigenvalues match the construction to 1e-8 relative (they carry the conditioning of V,
// bounded here by construction).

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/linalg/schur.h>
#include <support/random.h>
#include <algorithm>
#include <complex>
#include <limits>
#include <random>
#include <string>
#include <vector>
#include "support/reference.h"

namespace smc::linalg {
namespace {
namespace schur_test {

using smc::test::randn;

using Complex = std::complex<double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kC = 10.0;

struct Known {
  Eigen::MatrixXd M;
  std::vector<Complex> eigenvalues;
};

// n eigenvalues: about a third real, the rest in conjugate pairs, real parts of both signs and
// at least 0.1 away from the imaginary axis.
Known known_spectrum(std::mt19937& gen, int n) {
  std::uniform_real_distribution<double> re(0.1, 3.0);
  std::uniform_real_distribution<double> im(0.2, 4.0);
  std::bernoulli_distribution sign(0.5);
  Known k;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  int i = 0;
  while (i < n) {
    const double a = sign(gen) ? re(gen) : -re(gen);
    if (i + 1 < n && i % 3 != 0) {
      const double b = im(gen);
      D(i, i) = a;
      D(i, i + 1) = b;
      D(i + 1, i) = -b;
      D(i + 1, i + 1) = a;
      k.eigenvalues.emplace_back(a, b);
      k.eigenvalues.emplace_back(a, -b);
      i += 2;
    } else {
      D(i, i) = a;
      k.eigenvalues.emplace_back(a, 0.0);
      i += 1;
    }
  }
  // Well-conditioned but non-orthogonal V: orthogonal times a mild diagonal scaling.
  const Eigen::MatrixXd Qo = smc::test::ref::orthogonal_factor(randn(gen, n, n));
  Eigen::VectorXd scale(n);
  for (int j = 0; j < n; ++j) scale(j) = 1.0 + 0.5 * j / std::max(1, n - 1);
  const Eigen::MatrixXd V =
      Qo * scale.asDiagonal() *
      (Eigen::MatrixXd::Identity(n, n) + 0.1 * randn(gen, n, n) / std::sqrt(n));
  k.M = V * D * smc::test::ref::inverse(V);
  return k;
}

// Greedy matching of two multisets; returns the largest distance of the pairing.
double multiset_distance(std::vector<Complex> a, std::vector<Complex> b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (const Complex& x : a) {
    auto best = std::min_element(b.begin(), b.end(), [&](const Complex& p, const Complex& q) {
      return std::abs(p - x) < std::abs(q - x);
    });
    if (best == b.end()) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, std::abs(*best - x));
    b.erase(best);
  }
  return worst;
}

// Returns the larger of the reconstruction and unitarity errors over n ε (‖M‖-relative).
double check_decomposition(const Eigen::MatrixXd& M, const OrderedSchur& s) {
  const Eigen::Index n = M.rows();
  const double nd = static_cast<double>(n);
  if (s.U.rows() != n || s.U.cols() != n || s.S.rows() != n || s.S.cols() != n) {
    ADD_FAILURE() << "U is " << s.U.rows() << "x" << s.U.cols() << ", S is " << s.S.rows() << "x"
                  << s.S.cols() << ", expected " << n << "x" << n;
    return std::numeric_limits<double>::infinity();
  }
  const Eigen::MatrixXcd Mc = M.cast<Complex>();
  const double recon = (Mc - s.U * s.S * s.U.adjoint()).norm() / M.norm();
  const double unitary = (s.U.adjoint() * s.U - Eigen::MatrixXcd::Identity(n, n)).norm();
  EXPECT_LE(recon, kC * nd * kEps);
  EXPECT_LE(unitary, kC * nd * kEps);
  double below = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j + 1; i < n; ++i) below = std::max(below, std::abs(s.S(i, j)));
  }
  EXPECT_LE(below, kC * nd * kEps * M.norm());
  return std::max(recon, unitary) / (nd * kEps);
}

std::vector<Complex> diagonal_of(const Eigen::MatrixXcd& S) {
  std::vector<Complex> d;
  for (Eigen::Index i = 0; i < S.rows(); ++i) d.push_back(S(i, i));
  return d;
}

TEST(OrderedSchur, StableFirstOnKnownSpectra) {
  std::mt19937 gen(99);
  double worst = 0.0;
  for (const int n : {1, 2, 3, 5, 8, 13, 24, 40, 60}) {
    SCOPED_TRACE("n=" + std::to_string(n));
    const Known k = known_spectrum(gen, n);
    const auto stable = [](Complex l) { return l.real() < 0.0; };
    const OrderedSchur s = ordered_schur(k.M, stable);
    worst = std::max(worst, check_decomposition(k.M, s));
    const auto expected_count = std::count_if(k.eigenvalues.begin(), k.eigenvalues.end(), stable);
    EXPECT_EQ(s.selected, expected_count);
    for (Eigen::Index i = 0; i < n; ++i) {
      EXPECT_EQ(stable(s.S(i, i)), i < s.selected) << "position " << i << ": " << s.S(i, i);
    }
    EXPECT_LE(multiset_distance(k.eigenvalues, diagonal_of(s.S)), 1e-8 * k.M.norm());
    // The leading `selected` columns of U span the stable invariant subspace: M U1 = U1 S11.
    const Eigen::MatrixXcd U1 = s.U.leftCols(s.selected);
    const Eigen::MatrixXcd S11 = s.S.topLeftCorner(s.selected, s.selected);
    EXPECT_LE((k.M.cast<Complex>() * U1 - U1 * S11).norm(), kC * n * kEps * k.M.norm());
  }
  RecordProperty("worst_error_over_n_eps", std::to_string(worst));
}

TEST(OrderedSchur, OtherPredicates) {
  std::mt19937 gen(5);
  const Known k = known_spectrum(gen, 12);
  const std::vector<std::function<bool(Complex)>> predicates = {
      [](Complex l) { return std::abs(l) > 2.0; },
      [](Complex l) { return l.imag() > 0.0; },
      [](Complex l) { return l.real() > 0.0; },
      [](Complex) { return true; },
      [](Complex) { return false; },
  };
  for (std::size_t p = 0; p < predicates.size(); ++p) {
    SCOPED_TRACE("predicate " + std::to_string(p));
    const OrderedSchur s = ordered_schur(k.M, predicates[p]);
    check_decomposition(k.M, s);
    EXPECT_EQ(s.selected, std::count_if(k.eigenvalues.begin(), k.eigenvalues.end(), predicates[p]));
    for (Eigen::Index i = 0; i < 12; ++i) {
      EXPECT_EQ(predicates[p](s.S(i, i)), i < s.selected) << s.S(i, i);
    }
    EXPECT_LE(multiset_distance(k.eigenvalues, diagonal_of(s.S)), 1e-8 * k.M.norm());
  }
}

TEST(OrderedSchur, RepeatedAndDefectiveEigenvalues) {
  // diag(1, −1, 1, −1): repeated eigenvalues with zero coupling.
  const Eigen::MatrixXd D = Eigen::Vector4d(1.0, -1.0, 1.0, -1.0).asDiagonal();
  const auto stable = [](Complex l) { return l.real() < 0.0; };
  const OrderedSchur s = ordered_schur(D, stable);
  check_decomposition(D, s);
  EXPECT_EQ(s.selected, 2);
  EXPECT_NEAR(s.S(0, 0).real(), -1.0, 1e-15);
  EXPECT_NEAR(s.S(1, 1).real(), -1.0, 1e-15);
  EXPECT_NEAR(s.S(2, 2).real(), 1.0, 1e-15);
  EXPECT_NEAR(s.S(3, 3).real(), 1.0, 1e-15);

  // Jordan blocks J2(2) ⊕ J2(−3) in a rotated basis.
  std::mt19937 gen(8);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(4, 4);
  J << 2.0, 1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, -3.0, 1.0, 0.0, 0.0, 0.0, -3.0;
  const Eigen::MatrixXd Qo = smc::test::ref::orthogonal_factor(randn(gen, 4, 4));
  const Eigen::MatrixXd M = Qo * J * Qo.transpose();
  const OrderedSchur sj = ordered_schur(M, stable);
  check_decomposition(M, sj);
  EXPECT_EQ(sj.selected, 2);
  // A double (defective) eigenvalue is computed to about √ε.
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(std::abs(sj.S(i, i) - Complex(-3.0)), 0.0, 1e-7);
  for (int i = 2; i < 4; ++i) EXPECT_NEAR(std::abs(sj.S(i, i) - Complex(2.0)), 0.0, 1e-7);
}

TEST(OrderedSchur, AlreadyTriangularAndEmpty) {
  Eigen::MatrixXd T(3, 3);
  T << 4.0, 1.0, 2.0, 0.0, -1.0, 3.0, 0.0, 0.0, -2.0;
  const OrderedSchur s = ordered_schur(T, [](Complex l) { return l.real() < 0.0; });
  check_decomposition(T, s);
  EXPECT_EQ(s.selected, 2);
  EXPECT_LE(multiset_distance({-1.0, -2.0, 4.0}, diagonal_of(s.S)), 1e-14);
  EXPECT_NEAR(s.S(2, 2).real(), 4.0, 1e-14);

  const OrderedSchur e = ordered_schur(Eigen::MatrixXd(0, 0), [](Complex) { return true; });
  EXPECT_EQ(e.selected, 0);
  EXPECT_EQ(e.S.size(), 0);
}

TEST(OrderedSchur, RejectsBadInput) {
  const auto any = [](Complex) { return true; };
  EXPECT_THROW(ordered_schur(Eigen::MatrixXd::Ones(2, 3), any), InvalidArgument);
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(3, 3);
  M(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ordered_schur(M, any), InvalidArgument);
  M(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ordered_schur(M, any), InvalidArgument);
}

TEST(SortedByRealPart, OrdersAndPreservesTheMultiset) {
  std::mt19937 gen(31);
  std::normal_distribution<double> dist(0.0, 1.0);
  Eigen::VectorXcd v(40);
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    // Many ties in the real part (conjugate pairs and repeated reals).
    const double re = std::round(4.0 * dist(gen)) / 4.0;
    v(i) = Complex(re, i % 3 == 0 ? 0.0 : dist(gen));
  }
  const Eigen::VectorXcd s = sorted_by_real_part(v);
  ASSERT_EQ(s.size(), v.size());
  for (Eigen::Index i = 1; i < s.size(); ++i) EXPECT_LE(s(i - 1).real(), s(i).real());
  // Same multiset (exact: sorting only permutes).
  std::vector<Complex> a(v.data(), v.data() + v.size());
  std::vector<Complex> b(s.data(), s.data() + s.size());
  const auto lex = [](const Complex& x, const Complex& y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  };
  std::sort(a.begin(), a.end(), lex);
  std::sort(b.begin(), b.end(), lex);
  EXPECT_EQ(a, b);
  // Within equal real parts the order is by imaginary part, in one consistent direction.
  int ascending = 0, descending = 0;
  for (Eigen::Index i = 1; i < s.size(); ++i) {
    if (s(i - 1).real() != s(i).real() || s(i - 1).imag() == s(i).imag()) continue;
    (s(i - 1).imag() < s(i).imag() ? ascending : descending)++;
  }
  EXPECT_GT(ascending + descending, 5);
  EXPECT_TRUE(ascending == 0 || descending == 0) << ascending << " vs " << descending;
  // Deterministic: any permutation of the input gives the same output.
  std::vector<Complex> shuffled(v.data(), v.data() + v.size());
  std::shuffle(shuffled.begin(), shuffled.end(), gen);
  const Eigen::VectorXcd s2 =
      sorted_by_real_part(Eigen::Map<Eigen::VectorXcd>(shuffled.data(), v.size()));
  EXPECT_EQ(s, s2);
  // Empty input.
  EXPECT_EQ(sorted_by_real_part(Eigen::VectorXcd()).size(), 0);
}

}  // namespace schur_test
}  // namespace
}  // namespace smc::linalg
