// Tests of linalg::expm (scaling and squaring with Padé approximants) against closed forms,
// identities of the exponential, a long-double Taylor series at each Padé degree's bound, and
// SciPy's and Octave's expm (tests/data/linalg_scipy.json, linalg_octave.json).
//
// Errors are max |E − E_ref| / max |E_ref| (support/json_matrix.h's rel_error).

#include <gtest/gtest.h>

#include <gmock/gmock.h>
#include <smc/base/error.h>
#include <smc/linalg/expm.h>
#include <support/expect.h>
#include <support/json_matrix.h>
#include <support/random.h>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include "support/reference.h"

namespace smc::linalg {
namespace {
namespace expm_test {

using smc::test::load_json;
using smc::test::message_of;
using smc::test::randn;
using smc::test::rel_error;
using smc::test::to_matrix;
using ::testing::HasSubstr;

constexpr double kEps = std::numeric_limits<double>::epsilon();

TEST(Expm, OfADiagonalMatrixIsTheExponentialOfEachEntry) {
  const Eigen::VectorXd d =
      (Eigen::VectorXd(7) << -50.0, -1.0, 0.0, 0.5, 3.0, 20.0, 300.0).finished();
  const Eigen::MatrixXd E = expm(Eigen::MatrixXd(d.asDiagonal()));
  // s = ⌈log₂(‖A‖₁ / θ₁₃)⌉ = 6 squarings (expm.h), set by the largest entry for all of them.
  const double s = std::ceil(std::log2(300.0 / 5.371920351148152));
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    // Each squaring doubles an entry's relative error (2ˢ⁺¹ ε for the roundings), and e^x has
    // relative condition |x| (the approximant's backward error, u |x|).
    const double tol = 2.0 * kEps * (std::ldexp(1.0, static_cast<int>(s) + 1) + std::abs(d(i)));
    EXPECT_NEAR(E(i, i), std::exp(d(i)), tol * std::exp(d(i))) << "d = " << d(i);
    for (Eigen::Index j = 0; j < d.size(); ++j) {
      if (j != i) {
        EXPECT_EQ(E(i, j), 0.0);
      }
    }
  }
}

TEST(Expm, OfAJordanBlockIsTheTruncatedSeriesTimesTheEigenvalue) {
  // J = λ I + c N with N the nilpotent shift (Nᵏ = 0 for k ≥ 5):
  // e^J = e^λ (I + cN + (cN)²/2 + (cN)³/6 + (cN)⁴/24).
  const Eigen::Index n = 5;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n, n);
  N.diagonal(1).setOnes();
  for (const double lambda : {0.0, -2.0, 1.5}) {
    for (const double c : {1e-3, 1.0, 7.0}) {
      const Eigen::MatrixXd cN = c * N;
      Eigen::MatrixXd series = Eigen::MatrixXd::Identity(n, n);
      Eigen::MatrixXd term = Eigen::MatrixXd::Identity(n, n);
      for (int k = 1; k < n; ++k) {
        term = (term * cN / static_cast<double>(k)).eval();
        series += term;
      }
      const Eigen::MatrixXd J = lambda * Eigen::MatrixXd::Identity(n, n) + cN;
      EXPECT_LE(rel_error(expm(J), std::exp(lambda) * series), 1e-14)
          << "lambda = " << lambda << ", c = " << c;
    }
  }
}

TEST(Expm, OfARotationGeneratorIsTheRotation) {
  for (const double w : {1e-3, 0.1, 1.0, 10.0, 100.0}) {
    const Eigen::MatrixXd A = (Eigen::MatrixXd(2, 2) << 0.0, w, -w, 0.0).finished();
    const Eigen::MatrixXd R =
        (Eigen::MatrixXd(2, 2) << std::cos(w), std::sin(w), -std::sin(w), std::cos(w)).finished();
    // The rotation by w loses about ε·w to the squarings (its angle, not its norm, is lost).
    EXPECT_LE(rel_error(expm(A), R), 10.0 * kEps * std::max(1.0, w)) << "w = " << w;
  }
}

// The closed form of a 2×2 exponential (Cayley-Hamilton): with t = tr A / 2 and
// q = √(((a − d)/2)² + b c) (complex when negative), e^A = e^t (cosh q I + sinh q / q (A − t I)).
Eigen::MatrixXd expm_2x2(const Eigen::MatrixXd& A) {
  using Complex = std::complex<double>;
  const double t = 0.5 * (A(0, 0) + A(1, 1));
  const Complex q =
      std::sqrt(Complex(0.25 * (A(0, 0) - A(1, 1)) * (A(0, 0) - A(1, 1)) + A(0, 1) * A(1, 0)));
  const Complex sinhc = std::abs(q) < 1e-8 ? Complex(1.0) + q * q / 6.0 : std::sinh(q) / q;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2, 2);
  return std::exp(t) * (std::cosh(q).real() * I + sinhc.real() * (A - t * I));
}

TEST(Expm, OfA2x2MatchesItsEigendecompositionAndTheCayleyHamiltonForm) {
  // A = V diag(λ1, λ2) V⁻¹ with V = [2 1; 1 1] (V⁻¹ = [1 −1; −1 2], exact).
  const Eigen::MatrixXd V = (Eigen::MatrixXd(2, 2) << 2.0, 1.0, 1.0, 1.0).finished();
  const Eigen::MatrixXd Vinv = (Eigen::MatrixXd(2, 2) << 1.0, -1.0, -1.0, 2.0).finished();
  for (const auto& [l1, l2] :
       {std::pair{-1.0, -3.0}, std::pair{0.5, -0.25}, std::pair{4.0, -9.0}}) {
    const Eigen::MatrixXd A = V * Eigen::Vector2d(l1, l2).asDiagonal() * Vinv;
    const Eigen::MatrixXd E = V * Eigen::Vector2d(std::exp(l1), std::exp(l2)).asDiagonal() * Vinv;
    EXPECT_LE(rel_error(expm(A), E), 1e-14) << l1 << ", " << l2;
  }
  // Random 2×2s of norm 0.01 to 10, with real and complex eigenvalue pairs.
  std::mt19937 gen(2005);
  for (int k = 0; k < 40; ++k) {
    const double scale = std::pow(10.0, -2.0 + 3.0 * k / 40.0);
    const Eigen::MatrixXd A = scale * randn(gen, 2, 2);
    EXPECT_LE(rel_error(expm(A), expm_2x2(A)), 1e-13) << "A =\n" << A;
  }
}

TEST(Expm, MatchesALongDoubleTaylorSeriesAtEachPadeDegreesBound) {
  // ‖A‖₁ just below θ₃, θ₅, θ₇, θ₉, θ₁₃ and well above it (scaled). The series Σ Aᵏ/k! in long
  // double to 80 terms is exact to 1e-18 relative for ‖A‖₁ ≤ 8.
  using Ld = smc::test::ref::MatrixXld;
  std::mt19937 gen(53);
  const Eigen::MatrixXd M = randn(gen, 6, 6);
  const double norm = M.cwiseAbs().colwise().sum().maxCoeff();
  for (const double target : {1.4e-2, 0.25, 0.95, 2.09, 5.37, 8.0}) {
    const Eigen::MatrixXd A = M * (target / norm);
    const Ld Al = A.cast<long double>();
    Ld sum = Ld::Identity(6, 6);
    Ld term = Ld::Identity(6, 6);
    for (int k = 1; k <= 80; ++k) {
      term = (term * Al / static_cast<long double>(k)).eval();
      sum += term;
    }
    EXPECT_LE(rel_error(expm(A), sum.cast<double>()), 1e-14) << "norm1 = " << target;
  }
}

TEST(Expm, SatisfiesTheIdentitiesOfTheExponential) {
  std::mt19937 gen(2026);
  for (int k = 0; k < 30; ++k) {
    // Spectral radius about 0.01 to 3, so that e^A stays well conditioned (det e^A's
    // relative error is its condition number times ε).
    const Eigen::Index n = 1 + k % 9;
    const double scale = std::pow(10.0, -2.0 + 2.5 * k / 30.0);
    const Eigen::MatrixXd A = scale / std::sqrt(static_cast<double>(n)) * randn(gen, n, n);
    const Eigen::MatrixXd E = expm(A);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    SCOPED_TRACE("n = " + std::to_string(n) + ", scale = " + std::to_string(scale));
    // e^A e^−A = I, to the conditioning of the product (‖e^A‖ ‖e^−A‖).
    const Eigen::MatrixXd Einv = expm(-A);
    EXPECT_LE((E * Einv - I).cwiseAbs().maxCoeff(), 100.0 * kEps * E.norm() * Einv.norm());
    // e^A = (e^{A/2})².
    const Eigen::MatrixXd H = expm(0.5 * A);
    EXPECT_LE(rel_error(E, H * H), 1e-13 * std::max(1.0, H.norm() * H.norm() / E.norm()));
    // det e^A = e^{tr A}.
    EXPECT_NEAR(smc::test::ref::determinant(E) / std::exp(A.trace()), 1.0, 1e-12);
    // A commutes with e^A.
    EXPECT_LE((A * E - E * A).cwiseAbs().maxCoeff(), 100.0 * kEps * A.norm() * E.norm());
  }
}

TEST(Expm, IsAccurateForStableMatricesOfLargeNorm) {
  // A = U D Uᵀ, U orthogonal: e^A = U e^D Uᵀ, ‖A‖₂ = 1000. The relative condition number of
  // the exponential at a normal A is ‖A‖₂, so any method has forward errors of 1000 u ≈ 1e-13.
  std::mt19937 gen(1000);
  const Eigen::MatrixXd U = smc::test::ref::orthogonal_factor(randn(gen, 5, 5));
  const Eigen::VectorXd d = (Eigen::VectorXd(5) << -1000.0, -300.0, -20.0, -1.0, -0.1).finished();
  const Eigen::MatrixXd A = U * d.asDiagonal() * U.transpose();
  const Eigen::MatrixXd E = U * d.array().exp().matrix().asDiagonal() * U.transpose();
  EXPECT_LE(rel_error(expm(A), E), 1e-12);

  // Non-normal and large: [a b; 0 d] has e^A = [e^a, b (e^a − e^d)/(a − d); 0, e^d].
  for (const auto& [a, b, dd] : {std::tuple{-1.0, 1e4, -2.0}, std::tuple{-100.0, 1e3, -99.0},
                                 std::tuple{-3.0, -500.0, 2.0}}) {
    const Eigen::MatrixXd T = (Eigen::MatrixXd(2, 2) << a, b, 0.0, dd).finished();
    const Eigen::MatrixXd ET = (Eigen::MatrixXd(2, 2) << std::exp(a),
                                b * (std::exp(a) - std::exp(dd)) / (a - dd), 0.0, std::exp(dd))
                                   .finished();
    EXPECT_LE(rel_error(expm(T), ET), 1e-12) << "a = " << a << ", b = " << b << ", d = " << dd;
  }
}

// SciPy (Al-Mohy and Higham 2009) and Octave (balancing, [8/8] Padé) are independent methods;
// the largest differences are for the non-normal [−1 1e4; 0 −2] (1.2e-13 and 5.5e-13, where
// the two references differ by 6.7e-13) and the aircraft A (‖A‖₁ ≈ 614; Octave 1.6e-13).
TEST(Expm, MatchesSciPyAndOctave) {
  const nlohmann::json scipy = load_json("linalg_scipy.json");
  const nlohmann::json octave = load_json("linalg_octave.json");
  ASSERT_EQ(scipy.at("expm").size(), octave.at("expm").size());
  ASSERT_GE(scipy.at("expm").size(), 10u);
  for (std::size_t k = 0; k < scipy.at("expm").size(); ++k) {
    const nlohmann::json& c = scipy.at("expm")[k];
    const nlohmann::json& o = octave.at("expm")[k];
    const std::string name = c.at("name");
    ASSERT_EQ(o.at("name").get<std::string>(), name);
    const Eigen::MatrixXd E = expm(to_matrix(c.at("A")));
    EXPECT_LE(rel_error(E, to_matrix(c.at("expA"))), 1e-12) << name << " against SciPy";
    EXPECT_LE(rel_error(E, to_matrix(o.at("expA"))), 1e-12) << name << " against Octave";
  }
}

TEST(Expm, HandlesTheEmptyAndScalarCases) {
  EXPECT_EQ(expm(Eigen::MatrixXd(0, 0)).size(), 0);
  EXPECT_NEAR(expm(Eigen::MatrixXd::Constant(1, 1, 1.0))(0, 0), std::exp(1.0), 2.0 * kEps);
  EXPECT_EQ(expm(Eigen::MatrixXd::Zero(3, 3)), Eigen::MatrixXd::Identity(3, 3));
}

TEST(Expm, RefusesNonSquareNonFiniteAndOverflowingMatrices) {
  EXPECT_THAT(message_of([] { expm(Eigen::MatrixXd::Zero(2, 3)); }),
              HasSubstr("A must be square, got 2x3"));
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2, 2);
  A(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message_of([&] { expm(A); }), HasSubstr("NaN or infinite"));
  A(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(message_of([&] { expm(A); }), HasSubstr("NaN or infinite"));
  // ‖A‖₁ = 1e305 needs 1012 squarings.
  EXPECT_THAT(message_of([] { expm(Eigen::MatrixXd::Constant(1, 1, -1e305)); }),
              HasSubstr("more than 1000 squarings"));
  EXPECT_THROW(expm(Eigen::MatrixXd::Constant(2, 2, 1e308)), InvalidArgument);
  // e^800 is beyond the range of double.
  EXPECT_THAT(message_of([] { expm(Eigen::MatrixXd::Constant(1, 1, 800.0)); }),
              HasSubstr("overflows"));
}

}  // namespace expm_test
}  // namespace
}  // namespace smc::linalg
