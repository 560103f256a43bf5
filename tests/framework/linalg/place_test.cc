// Tests of linalg::place. Every check is on eig(A − B K) computed here, never on stored gains.
//
// Tolerances (relative pole error |achieved − requested| / max(1, |requested|)):
// - 1e-8 for n ≤ 30 with n/m ≤ 5 and for the Edwards-Spurgeon plants. Measured worst cases
//   are ≈ 1e-11 (random) and ≈ 3e-13 (plants); the bound leaves room for other BLAS/compilers.
// - 1e-7 for n = 60, m = 6. The error grows like ε·κ(X)·‖B K‖ / |λ|, and a robust
//   eigenvector matrix X for n/m = 10 still has κ(X) ≈ 1e4-1e6: the measured worst over ten
//   seeds is 5e-9.
// - single input: 1e-7 up to n = 6, measured worst 9e-9 over 50 seeds. K is unique, and
//   κ(X) of random single-input loops grows fast (≈ 1e5 at n = 6, 1e7 at n = 8): rounding
//   A − b K alone moves the eigenvalues by ≈ ε κ(X) ‖A − b K‖.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/linalg/pinv.h>
#include <smc/linalg/place.h>
#include <support/expect.h>
#include <support/poles.h>
#include <support/random.h>
#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>
#include "support/reference.h"
#include "support/sanitized.h"

namespace {
namespace place_test {

using smc::test::message_of;
using smc::test::pole_error;
using smc::test::randn;

using Complex = std::complex<double>;
using Eigen::Index;
using smc::DesignError;
using smc::InvalidArgument;
using smc::linalg::place;
using smc::linalg::PlaceOptions;
using smc::linalg::PlaceResult;
using ::testing::HasSubstr;

// n poles in the box [−box, −0.5] × [−box, box], pairwise at least `separation` apart (a pair
// also from its own conjugate), complex ones in exact conjugate pairs.
Eigen::VectorXcd random_poles(std::mt19937& gen, Index n, double box, double separation,
                              bool allow_complex = true) {
  std::uniform_real_distribution<double> re(-box, -0.5);
  std::uniform_real_distribution<double> im(separation, box);
  std::vector<Complex> poles;
  const auto fits = [&](Complex z) {
    return std::all_of(poles.begin(), poles.end(),
                       [&](Complex p) { return std::abs(p - z) >= separation; });
  };
  for (int attempt = 0; static_cast<Index>(poles.size()) < n; ++attempt) {
    if (attempt > 100000) throw std::runtime_error("random_poles: box too small");
    const bool pair = allow_complex && static_cast<Index>(poles.size()) + 2 <= n && gen() % 2;
    const Complex z = pair ? Complex(re(gen), im(gen)) : Complex(re(gen), 0.0);
    if (!fits(z) || (pair && !fits(std::conj(z)))) continue;
    poles.push_back(z);
    if (pair) poles.push_back(std::conj(z));
  }
  std::shuffle(poles.begin(), poles.end(), gen);
  return Eigen::Map<Eigen::VectorXcd>(poles.data(), n);
}

Eigen::VectorXcd closed_loop_eigenvalues(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                         const Eigen::MatrixXd& K) {
  return smc::test::ref::eigenvalues(A - B * K);
}

// The checks every successful placement must pass.
void expect_placed(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                   const Eigen::VectorXcd& poles, const PlaceResult& result, double tol) {
  const Index n = A.rows();
  ASSERT_EQ(result.K.rows(), B.cols());
  ASSERT_EQ(result.K.cols(), n);
  ASSERT_TRUE(result.K.allFinite());
  const Eigen::VectorXcd eig = closed_loop_eigenvalues(A, B, result.K);
  EXPECT_LE(pole_error(poles, eig), tol);
  // The reported figures describe the same closed loop.
  EXPECT_LE(result.max_pole_error, tol);
  ASSERT_EQ(result.requested_poles.size(), n);
  ASSERT_EQ(result.achieved_poles.size(), n);
  EXPECT_LE(pole_error(result.requested_poles, poles), 1e-12);  // a permutation of the input
  // Two eigenvalue solvers (place's own and Eigen's here) agree to the eigenvalues'
  // conditioning, which is what tol allows for.
  EXPECT_LE(pole_error(result.achieved_poles, eig), std::max(1e-12, tol));
  for (Index i = 0; i < n; ++i) {
    EXPECT_LE(std::abs(result.achieved_poles(i) - result.requested_poles(i)),
              tol * std::max(1.0, std::abs(result.requested_poles(i))));
  }
  for (Index i = 1; i < n; ++i) {  // sorted by real part
    EXPECT_LE(result.requested_poles(i - 1).real(), result.requested_poles(i).real());
  }
  EXPECT_GE(result.eigenvector_condition, 1.0 - 1e-12);
  EXPECT_TRUE(std::isfinite(result.eigenvector_condition));
}

std::string scientific(double x) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(2) << x;
  return out.str();
}

TEST(PlaceTest, RandomMultiInputModerateSizes) {
  struct Size {
    Index n, m;
  };
  double worst = 0.0;
  for (const Size size : {Size{3, 2}, Size{4, 2}, Size{6, 3}, Size{8, 2}, Size{10, 4}, Size{12, 3},
                          Size{16, 4}, Size{20, 5}, Size{20, 6}, Size{30, 6}}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE("n = " + std::to_string(size.n) + ", m = " + std::to_string(size.m) +
                   ", seed = " + std::to_string(seed));
      std::mt19937 gen(seed * 7919u + static_cast<unsigned>(size.n * 31 + size.m));
      const Eigen::MatrixXd A = randn(gen, size.n, size.n);
      const Eigen::MatrixXd B = randn(gen, size.n, size.m);
      // Seed 3: real poles only, on a segment long enough to keep them 0.5 apart.
      const bool mixed = seed != 3;
      const double box = mixed ? 8.0 : std::max(8.0, static_cast<double>(size.n));
      const Eigen::VectorXcd poles = random_poles(gen, size.n, box, 0.5, mixed);
      const PlaceResult result = place(A, B, poles);
      expect_placed(A, B, poles, result, 1e-8);
      EXPECT_GE(result.iterations, 1);
      EXPECT_LE(result.iterations, PlaceOptions{}.max_iterations);
      worst = std::max(worst, pole_error(poles, closed_loop_eigenvalues(A, B, result.K)));
    }
  }
  RecordProperty("worst_relative_pole_error", scientific(worst));
}

TEST(PlaceTest, RandomSixtyStatesSixInputs) {
  double worst = 0.0;
  // One placement takes about 15 s under the sanitizers (Eigen's bounds checks at -O1).
  const unsigned seeds = smc::test::kSanitized ? 1 : 3;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    SCOPED_TRACE("seed = " + std::to_string(seed));
    std::mt19937 gen(seed);
    const Eigen::MatrixXd A = randn(gen, 60, 60);
    const Eigen::MatrixXd B = randn(gen, 60, 6);
    const Eigen::VectorXcd poles = random_poles(gen, 60, 10.0, 0.5);
    const PlaceResult result = place(A, B, poles);
    expect_placed(A, B, poles, result, 1e-7);
    worst = std::max(worst, pole_error(poles, closed_loop_eigenvalues(A, B, result.K)));
  }
  RecordProperty("worst_relative_pole_error", scientific(worst));
}

TEST(PlaceTest, SingleInputHasNoIterations) {
  for (const Index n : {1, 2, 3, 4, 5, 6}) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", seed = " + std::to_string(seed));
      std::mt19937 gen(100u * seed + static_cast<unsigned>(n));
      const Eigen::MatrixXd A = randn(gen, n, n);
      const Eigen::MatrixXd b = randn(gen, n, 1);
      const Eigen::VectorXcd poles = random_poles(gen, n, 4.0, 0.5);
      const PlaceResult result = place(A, b, poles);
      expect_placed(A, b, poles, result, 1e-7);
      EXPECT_EQ(result.iterations, 0);
    }
  }
}

// For one input the gain is unique: compare with Ackermann's formula k = e_nᵀ C⁻¹ p(A).
TEST(PlaceTest, SingleInputMatchesAckermann) {
  for (const Index n : {2, 3, 4}) {
    std::mt19937 gen(7u + static_cast<unsigned>(n));
    const Eigen::MatrixXd A = randn(gen, n, n);
    const Eigen::MatrixXd b = randn(gen, n, 1);
    const Eigen::VectorXcd poles = random_poles(gen, n, 3.0, 0.5);
    Eigen::MatrixXd C(n, n);
    C.col(0) = b;
    for (Index k = 1; k < n; ++k) C.col(k) = A * C.col(k - 1);
    Eigen::MatrixXcd pA = Eigen::MatrixXcd::Identity(n, n);
    for (const Complex& p : poles)
      pA = pA * (A.cast<Complex>() - p * Eigen::MatrixXcd::Identity(n, n));
    const Eigen::RowVectorXd last = Eigen::RowVectorXd::Unit(n, n - 1);
    const Eigen::RowVectorXd ackermann = last * smc::test::ref::inverse(C) * pA.real();
    const PlaceResult result = place(A, b, poles);
    const double cond_c =
        smc::test::ref::singular_values(C)(0) / smc::test::ref::singular_values(C)(n - 1);
    EXPECT_LE((result.K - ackermann).norm(), 1e-12 * cond_c * std::max(1.0, ackermann.norm()))
        << "n = " << n << ", cond(C) = " << cond_c;
  }
}

// A pole repeated k ≤ rank B times: the closed loop must have k independent eigenvectors
// for it (nullity of A − B K − λI equal to k), not a Jordan block.
TEST(PlaceTest, RepeatedPolesUpToRankBAreSemisimple) {
  struct Case {
    Index n, m;
    std::vector<std::pair<Complex, int>> poles;  // (pole, multiplicity)
  };
  const std::vector<Case> cases = {
      {4, 2, {{-1.0, 2}, {-2.0, 2}}},
      {9, 3, {{-1.0, 3}, {-2.0, 2}, {Complex(-3, 1), 2}, {Complex(-3, -1), 2}}},
      {12, 4, {{-2.0, 4}, {Complex(-1, 2), 3}, {Complex(-1, -2), 3}, {-4.0, 1}, {-5.0, 1}}},
  };
  for (std::size_t c = 0; c < cases.size(); ++c) {
    SCOPED_TRACE("case " + std::to_string(c));
    const Case& test = cases[c];
    std::mt19937 gen(static_cast<unsigned>(c) + 11u);
    const Eigen::MatrixXd A = randn(gen, test.n, test.n);
    const Eigen::MatrixXd B = randn(gen, test.n, test.m);
    Eigen::VectorXcd poles(test.n);
    Index k = 0;
    for (const auto& [p, count] : test.poles) {
      for (int j = 0; j < count; ++j) poles(k++) = p;
    }
    ASSERT_EQ(k, test.n);
    const PlaceResult result = place(A, B, poles);
    expect_placed(A, B, poles, result, 1e-8);
    const Eigen::MatrixXcd closed = (A - B * result.K).cast<Complex>();
    for (const auto& [p, count] : test.poles) {
      const Eigen::MatrixXcd shifted = closed - p * Eigen::MatrixXcd::Identity(test.n, test.n);
      const Eigen::VectorXd sv = smc::test::ref::singular_values(shifted);
      const Index kept = test.n - count;  // number of nonzero singular values
      EXPECT_LE(sv(kept), 1e-8 * sv(0)) << "pole " << p << " is not semisimple";
      EXPECT_GE(sv(kept - 1), 1e-4 * sv(0)) << "pole " << p << " has extra multiplicity";
    }
  }
}

// B of rank 2 with 4 columns: place works in the range of B and K lies in the row space of B.
TEST(PlaceTest, RankDeficientB) {
  std::mt19937 gen(5);
  const Eigen::MatrixXd A = randn(gen, 8, 8);
  const Eigen::MatrixXd B = randn(gen, 8, 2) * randn(gen, 2, 4);
  ASSERT_EQ(smc::linalg::rank(B), 2);
  Eigen::VectorXcd poles(8);  // a double pole is allowed with rank B = 2
  poles << -1.5, -1.5, -2.0, -3.0, Complex(-1, 1), Complex(-1, -1), Complex(-4, 2), Complex(-4, -2);
  const PlaceResult result = place(A, B, poles);
  expect_placed(A, B, poles, result, 1e-8);
  const Eigen::MatrixXd projector = smc::linalg::pinv(B) * B;  // onto the row space of B
  EXPECT_LE((projector * result.K - result.K).norm(), 1e-10 * result.K.norm());

  Eigen::VectorXcd triple = poles;
  triple(2) = -1.5;
  EXPECT_THAT(message_of([&] { place(A, B, triple); }),
              HasSubstr("is requested 3 times but rank(B) = 2"));
}

Eigen::MatrixXd to_matrix(const nlohmann::json& j) {
  if (!j.at(0).is_array()) {  // a single input stored as a flat list
    Eigen::MatrixXd M(j.size(), 1);
    for (std::size_t i = 0; i < j.size(); ++i) M(static_cast<Index>(i), 0) = j[i].get<double>();
    return M;
  }
  Eigen::MatrixXd M(j.size(), j[0].size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    for (std::size_t k = 0; k < j[i].size(); ++k) {
      M(static_cast<Index>(i), static_cast<Index>(k)) = j[i][k].get<double>();
    }
  }
  return M;
}

TEST(PlaceTest, EdwardsSpurgeonPlants) {
  std::ifstream file(std::string(SMC_TEST_DATA_DIR) + "/es_plants.json");
  ASSERT_TRUE(file) << "cannot open es_plants.json in " << SMC_TEST_DATA_DIR;
  const nlohmann::json data = nlohmann::json::parse(file);
  int count = 0;
  for (const auto& [name, plant] : data.at("plants").items()) {
    SCOPED_TRACE(name);
    const Eigen::MatrixXd A = to_matrix(plant.at("A"));
    const Eigen::MatrixXd B = to_matrix(plant.at("B"));
    const Index n = A.rows();
    ASSERT_EQ(B.rows(), n);
    // Distinct poles: a pair −1 ± i and −2, −3, ….
    Eigen::VectorXcd poles(n);
    poles(0) = Complex(-1, 1);
    poles(1) = Complex(-1, -1);
    for (Index k = 2; k < n; ++k) poles(k) = -static_cast<double>(k);
    expect_placed(A, B, poles, place(A, B, poles), 1e-8);
    // Multi-input: each real pole doubled, as far as rank B allows.
    if (smc::linalg::rank(B) >= 2 && n >= 4) {
      Eigen::VectorXcd doubled(n);
      for (Index k = 0; k < n; ++k) doubled(k) = -1.0 - static_cast<double>(k / 2);
      expect_placed(A, B, doubled, place(A, B, doubled), 1e-8);
    }
    ++count;
  }
  EXPECT_EQ(count, 10);
}

TEST(PlaceTest, ZeroIterationsStillPlaces) {
  std::mt19937 gen(3);
  const Eigen::MatrixXd A = randn(gen, 10, 10);
  const Eigen::MatrixXd B = randn(gen, 10, 3);
  const Eigen::VectorXcd poles = random_poles(gen, 10, 5.0, 0.5);
  PlaceOptions options;
  options.max_iterations = 0;
  const PlaceResult result = place(A, B, poles, options);
  EXPECT_EQ(result.iterations, 0);
  expect_placed(A, B, poles, result, 1e-8);
}

TEST(PlaceTest, NearlyConjugatePairIsCompletedExactly) {
  std::mt19937 gen(9);
  const Eigen::MatrixXd A = randn(gen, 3, 3);
  const Eigen::MatrixXd B = randn(gen, 3, 1);
  Eigen::VectorXcd poles(3);
  poles << Complex(-1, 2), Complex(-1 + 1e-13, -2 - 1e-13), Complex(-3, 1e-14);
  const PlaceResult result = place(A, B, poles);
  expect_placed(A, B, poles, result, 1e-8);
  const Eigen::VectorXcd& r = result.requested_poles;
  const Index pair = r(0).imag() == 0.0 ? 1 : 0;
  EXPECT_EQ(r(pair), std::conj(r(pair + 1)));
  EXPECT_EQ(r(pair == 0 ? 2 : 0).imag(), 0.0);
}

TEST(PlaceTest, RejectsMalformedArguments) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(3, 3);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(3, 2);
  const Eigen::VectorXcd poles =
      Eigen::VectorXcd::Constant(3, -1.0) - Eigen::VectorXcd::LinSpaced(3, 0.0, 2.0);
  EXPECT_THROW(place(Eigen::MatrixXd::Random(3, 2), B, poles), InvalidArgument);
  EXPECT_THAT(message_of([&] { place(Eigen::MatrixXd::Random(3, 2), B, poles); }),
              HasSubstr("A must be square"));
  EXPECT_THAT(message_of([&] { place(A, Eigen::MatrixXd::Random(4, 2), poles); }),
              HasSubstr("B must have 3 rows"));
  EXPECT_THAT(message_of([&] { place(A, B, poles.head(2)); }), HasSubstr("expected 3 poles"));
  Eigen::MatrixXd bad = A;
  bad(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message_of([&] { place(bad, B, poles); }), HasSubstr("NaN"));
  Eigen::VectorXcd bad_poles = poles;
  bad_poles(0) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(message_of([&] { place(A, B, bad_poles); }), HasSubstr("pole is NaN or infinite"));
  PlaceOptions options;
  options.max_iterations = -1;
  EXPECT_THAT(message_of([&] { place(A, B, poles, options); }), HasSubstr("max_iterations"));
  options = PlaceOptions{};
  options.rtol = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message_of([&] { place(A, B, poles, options); }), HasSubstr("rtol"));
}

TEST(PlaceTest, RejectsUnpairedComplexPole) {
  std::mt19937 gen(2);
  const Eigen::MatrixXd A = randn(gen, 3, 3);
  const Eigen::MatrixXd B = randn(gen, 3, 2);
  Eigen::VectorXcd poles(3);
  poles << Complex(-1, 2), Complex(-1, -2.5), -3.0;
  EXPECT_THROW(place(A, B, poles), InvalidArgument);
  EXPECT_THAT(message_of([&] { place(A, B, poles); }),
              HasSubstr("pole -1 + 2j has no conjugate partner -1 - 2j"));
  poles << Complex(-1, 2), Complex(-1, 2), -3.0;
  EXPECT_THAT(message_of([&] { place(A, B, poles); }), HasSubstr("no conjugate partner"));
}

TEST(PlaceTest, RejectsMultiplicityAboveRankB) {
  std::mt19937 gen(4);
  const Eigen::MatrixXd A = randn(gen, 4, 4);
  const Eigen::MatrixXd b = randn(gen, 4, 1);
  Eigen::VectorXcd poles(4);
  poles << -1.0, -1.0, -2.0, -3.0;
  EXPECT_THROW(place(A, b, poles), InvalidArgument);
  EXPECT_THAT(message_of([&] { place(A, b, poles); }),
              HasSubstr("pole -1 is requested 2 times but rank(B) = 1"));
}

TEST(PlaceTest, UncontrollablePairThrowsDesignErrorNamingTheMode) {
  // A decoupled mode at 7.25 that B does not reach, hidden by an orthogonal change of basis.
  std::mt19937 gen(6);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A.topLeftCorner(3, 3) = randn(gen, 3, 3);
  A(3, 3) = 7.25;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4, 2);
  B.topRows(3) = randn(gen, 3, 2);
  const Eigen::MatrixXd Q = smc::test::ref::orthogonal_factor(randn(gen, 4, 4));
  const Eigen::MatrixXd At = Q * A * Q.transpose();
  const Eigen::MatrixXd Bt = Q * B;
  Eigen::VectorXcd poles(4);
  poles << -1.0, -2.0, -3.0, -4.0;
  EXPECT_THROW(place(At, Bt, poles), DesignError);
  const std::string message = message_of([&] { place(At, Bt, poles); });
  EXPECT_THAT(message, HasSubstr("not controllable"));
  EXPECT_THAT(message, HasSubstr("[7.25]"));
}

// Four poles within 3e-7 of each other with one input: the closed loop is nearly a 4×4 Jordan
// block, whose eigenvalues no floating-point method resolves to better than ≈ ε^(1/4).
TEST(PlaceTest, InaccuratePlacementThrowsDesignError) {
  std::mt19937 gen(8);
  const Eigen::MatrixXd A = randn(gen, 4, 4);
  const Eigen::MatrixXd b = randn(gen, 4, 1);
  Eigen::VectorXcd poles(4);
  poles << -1.0, -1.0 - 1e-7, -1.0 - 2e-7, -1.0 - 3e-7;
  EXPECT_THROW(place(A, b, poles), DesignError);
  const std::string message = message_of([&] { place(A, b, poles); });
  EXPECT_THAT(message, HasSubstr("could not be placed accurately"));
  EXPECT_THAT(message, HasSubstr("requested [-1, -1, -1, -1]"));
  EXPECT_THAT(message, HasSubstr("achieved ["));
}

}  // namespace place_test
}  // namespace
