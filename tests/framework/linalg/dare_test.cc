// Tests of linalg::dare (structure-preserving doubling + Newton-Hewer) by residuals and
// closed-loop poles recomputed here, scalar closed forms, singular and undetectable cases,
// SciPy's solve_discrete_are and Octave's dare (tests/data/linalg_scipy.json,
// linalg_octave.json), and the refusals (kNotConverged, for problems too ill-conditioned to
// solve, is not provoked here).
//
// The residual is that of dare.h, recomputed here with Eigen's inverse:
//   ‖AᵀXA − X − (AᵀXB + N)(R + BᵀXB)⁻¹(BᵀXA + Nᵀ) + Q‖_F
//     / (‖Q‖_F + ‖X‖_F + ‖A‖_F² ‖X‖_F + ‖(AᵀXB + N)(R + BᵀXB)⁻¹(BᵀXA + Nᵀ)‖_F).

#include <gtest/gtest.h>

#include <gmock/gmock.h>
#include <smc/base/error.h>
#include <smc/linalg/dare.h>
#include <support/expect.h>
#include <support/json_matrix.h>
#include <support/random.h>
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include "support/reference.h"

namespace smc::linalg {
namespace {
namespace dare_test {

using smc::test::load_json;
using smc::test::message_of;
using smc::test::randn;
using smc::test::rel_error;
using smc::test::to_matrix;
using ::testing::HasSubstr;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kResidualBound = 1e-12;

double residual_of(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                   const Eigen::MatrixXd& R, const Eigen::MatrixXd& N, const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd Nm = N.size() == 0 ? Eigen::MatrixXd::Zero(B.rows(), B.cols()) : N;
  const Eigen::MatrixXd S = R + B.transpose() * X * B;
  const Eigen::MatrixXd term = (A.transpose() * X * B + Nm) * smc::test::ref::inverse(S) *
                               (B.transpose() * X * A + Nm.transpose());
  const Eigen::MatrixXd res = A.transpose() * X * A - X - term + Q;
  return res.norm() / (Q.norm() + X.norm() + A.squaredNorm() * X.norm() + term.norm());
}

// Every property of a stabilizing solution; returns the residual recomputed here.
double check_solution(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                      const Eigen::MatrixXd& R, const Eigen::MatrixXd& N, const DareSolution& sol) {
  const Eigen::Index n = A.rows();
  const double nd = static_cast<double>(n);
  EXPECT_EQ(sol.X.rows(), n);
  EXPECT_EQ(sol.X.cols(), n);
  EXPECT_EQ(sol.K.rows(), B.cols());
  EXPECT_EQ(sol.K.cols(), n);
  const double res = residual_of(A, B, Q, R, N, sol.X);
  EXPECT_LE(res, kResidualBound);
  EXPECT_NEAR(sol.residual, res, 10.0 * nd * kEps);
  EXPECT_NEAR(dare_residual(A, B, Q, R, sol.X, N), res, 10.0 * nd * kEps);
  // Symmetric.
  EXPECT_LE((sol.X - sol.X.transpose()).norm(), nd * kEps * sol.X.norm());
  // K = (R + BᵀXB)⁻¹ (BᵀXA + Nᵀ).
  const Eigen::MatrixXd Nm = N.size() == 0 ? Eigen::MatrixXd::Zero(B.rows(), B.cols()) : N;
  const Eigen::MatrixXd K = smc::test::ref::solve_columns(
      R + B.transpose() * sol.X * B, B.transpose() * sol.X * A + Nm.transpose());
  EXPECT_LE(rel_error(sol.K, K), 1e-10);
  // A − B K Schur stable, its poles (computed here) those reported, sorted by modulus.
  const Eigen::VectorXcd poles = smc::test::ref::eigenvalues(A - B * sol.K);
  EXPECT_LT(poles.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_EQ(sol.closed_loop_poles.size(), n);
  EXPECT_LT(sol.closed_loop_poles.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_NEAR(sol.closed_loop_poles.cwiseAbs().maxCoeff(), poles.cwiseAbs().maxCoeff(), 1e-8);
  for (Eigen::Index i = 1; i < sol.closed_loop_poles.size(); ++i) {
    EXPECT_LE(std::abs(sol.closed_loop_poles(i - 1)), std::abs(sol.closed_loop_poles(i)));
  }
  EXPECT_GT(sol.iterations, 0);
  return res;
}

// The scalar DARE x = a²x − (a b x + n)² / (r + b² x) + q, times r + b² x, is
// b² x² + (r − a² r − q b² + 2 a b n) x − (q r − n²) = 0; with q r − n² ≥ 0 its larger root is
// the stabilizing solution (computed without cancellation).
double scalar_solution(double a, double b, double q, double r, double n) {
  const double p2 = b * b;
  const double p1 = r - a * a * r - q * b * b + 2.0 * a * b * n;
  const double p0 = -(q * r - n * n);
  const double root = std::sqrt(p1 * p1 - 4.0 * p2 * p0);
  return p1 > 0.0 ? -2.0 * p0 / (p1 + root) : (-p1 + root) / (2.0 * p2);
}

TEST(Dare, SolvesScalarEquationsInClosedForm) {
  struct Case {
    double a, b, q, r, n;
  };
  // Stable, unstable, singular (a = 0), Q = 0 with a = 2 (X = r (a² − 1) / b²: doubling alone
  // stays at the non-stabilizing X = 0), and with cross terms.
  for (const Case& c :
       {Case{0.5, 1.0, 1.0, 1.0, 0.0}, Case{2.0, 1.0, 1.0, 1.0, 0.0}, Case{0.0, 2.0, 3.0, 0.5, 0.0},
        Case{2.0, 1.0, 0.0, 1.0, 0.0}, Case{3.0, 0.1, 0.0, 2.0, 0.0}, Case{1.5, 1.0, 2.0, 1.0, 0.5},
        Case{-1.2, 0.3, 1.0, 4.0, -1.0}, Case{0.9, 1.0, 1e-6, 1.0, 0.0}}) {
    const Eigen::MatrixXd A = Eigen::MatrixXd::Constant(1, 1, c.a);
    const Eigen::MatrixXd B = Eigen::MatrixXd::Constant(1, 1, c.b);
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Constant(1, 1, c.q);
    const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, c.r);
    const Eigen::MatrixXd N = Eigen::MatrixXd::Constant(1, 1, c.n);
    SCOPED_TRACE("a = " + std::to_string(c.a) + ", q = " + std::to_string(c.q) +
                 ", n = " + std::to_string(c.n));
    const DareSolution sol = dare(A, B, Q, R, N);
    const double x = scalar_solution(c.a, c.b, c.q, c.r, c.n);
    EXPECT_NEAR(sol.X(0, 0), x, 1e-13 * std::max(1.0, x));
    const double k = (c.a * c.b * x + c.n) / (c.r + c.b * c.b * x);
    EXPECT_NEAR(sol.K(0, 0), k, 1e-12 * std::max(1.0, std::abs(k)));
    check_solution(A, B, Q, R, N, sol);
  }
}

struct System {
  Eigen::MatrixXd A, B, Q, R, N;
};

// A with spectral radius 1.3 (some modes unstable), Q = CᵀC of rank n/2 + 1, R = WᵀW + I, and
// with a cross term Q = CᵀC + N R⁻¹ Nᵀ (so Q − N R⁻¹ Nᵀ ⪰ 0).
System random_system(int n, int m, bool cross, unsigned seed) {
  std::mt19937 gen(seed);
  System s;
  s.A = randn(gen, n, n);
  s.A *= 1.3 / smc::test::ref::eigenvalues(s.A).cwiseAbs().maxCoeff();
  s.B = randn(gen, n, m);
  const Eigen::MatrixXd C = randn(gen, n / 2 + 1, n);
  s.Q = C.transpose() * C;
  const Eigen::MatrixXd W = randn(gen, m, m);
  s.R = W.transpose() * W + Eigen::MatrixXd::Identity(m, m);
  if (cross) {
    s.N = randn(gen, n, m);
    s.Q += s.N * smc::test::ref::inverse(s.R) * s.N.transpose();
    s.Q = 0.5 * (s.Q + s.Q.transpose()).eval();
  }
  return s;
}

TEST(Dare, SolvesRandomStabilizableSystems) {
  int count = 0;
  for (int n = 1; n <= 20; n += (n < 6 ? 1 : 7)) {
    for (int m = 1; m <= std::min(4, n); ++m) {
      for (const bool cross : {false, true}) {
        for (unsigned seed = 0; seed < 3; ++seed) {
          const System s = random_system(n, m, cross, 100u * n + 10u * m + seed);
          SCOPED_TRACE("n = " + std::to_string(n) + ", m = " + std::to_string(m) +
                       (cross ? " with N" : "") + ", seed = " + std::to_string(seed));
          const DareSolution sol = dare(s.A, s.B, s.Q, s.R, s.N);
          check_solution(s.A, s.B, s.Q, s.R, s.N, sol);
          EXPECT_LE(sol.iterations, 40);
          ++count;
        }
      }
    }
  }
  EXPECT_GE(count, 100);
}

TEST(Dare, AllowsASingularA) {
  // A pure delay chain x1 ← x2 ← … ← x5 ← u: A nilpotent. With Q = I, R = 1, X = diag(1..5)
  // (each state costs once per step until it has left the chain) and K = 0.
  const int n = 5;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  A.diagonal(1).setOnes();
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, 1);
  B(n - 1, 0) = 1.0;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const DareSolution sol = dare(A, B, I, Eigen::MatrixXd::Identity(1, 1));
  check_solution(A, B, I, Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd(), sol);
  const Eigen::VectorXd diag = Eigen::VectorXd::LinSpaced(n, 1.0, 5.0);
  EXPECT_LE(rel_error(sol.X, Eigen::MatrixXd(diag.asDiagonal())), 1e-14);
  EXPECT_LE(sol.K.cwiseAbs().maxCoeff(), 1e-14);
  // A = 0: X = Q, K = 0.
  std::mt19937 gen(7);
  const Eigen::MatrixXd Bz = randn(gen, 3, 2);
  const Eigen::MatrixXd C = randn(gen, 3, 3);
  const Eigen::MatrixXd Q = C.transpose() * C;
  const DareSolution zero =
      dare(Eigen::MatrixXd::Zero(3, 3), Bz, Q, Eigen::MatrixXd::Identity(2, 2));
  EXPECT_LE(rel_error(zero.X, Q), 1e-15);
  EXPECT_LE(zero.K.cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Dare, FindsTheStabilizingSolutionWhenQDoesNotSeeAnUnstableMode) {
  // Q = 0 and A unstable: the solution is the minimum-energy stabilizer, which moves each
  // unstable pole z to 1/z̄ (a classical result) and leaves the stable ones.
  std::mt19937 gen(31);
  const Eigen::MatrixXd V = randn(gen, 4, 4);
  const Eigen::VectorXd z = (Eigen::VectorXd(4) << 2.0, -1.5, 0.5, 0.2).finished();
  const Eigen::MatrixXd A = V * z.asDiagonal() * smc::test::ref::inverse(V);
  const Eigen::MatrixXd B = randn(gen, 4, 2);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(4, 4);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(2, 2);
  const DareSolution sol = dare(A, B, Q, R);
  check_solution(A, B, Q, R, Eigen::MatrixXd(), sol);
  const Eigen::VectorXd expected = (Eigen::VectorXd(4) << 0.2, 0.5, 1.0 / 1.5, 0.5).finished();
  Eigen::VectorXd moduli = sol.closed_loop_poles.cwiseAbs();
  std::sort(moduli.begin(), moduli.end());
  Eigen::VectorXd sorted_expected = expected;
  std::sort(sorted_expected.begin(), sorted_expected.end());
  EXPECT_LE((moduli - sorted_expected).cwiseAbs().maxCoeff(), 1e-10);
}

// SciPy's QZ and Octave's SLICOT solve the extended pencil, a method independent of doubling.
// The aircraft sampled at 20 ms (‖X‖ ≈ 1.7e6, a closed-loop pole at 0.968) is the least
// accurate reference: Octave's X has residual 2.8e-13 (this solver's 1.5e-17, SciPy's 4.9e-16)
// and differs from this X by 8e-10 relative; elsewhere both agree to 1e-12.
TEST(Dare, MatchesSciPyAndOctave) {
  const nlohmann::json scipy = load_json("linalg_scipy.json");
  const nlohmann::json octave = load_json("linalg_octave.json");
  ASSERT_EQ(scipy.at("dare").size(), octave.at("dare").size());
  ASSERT_GE(scipy.at("dare").size(), 10u);
  for (std::size_t k = 0; k < scipy.at("dare").size(); ++k) {
    const nlohmann::json& c = scipy.at("dare")[k];
    const nlohmann::json& o = octave.at("dare")[k];
    const std::string name = c.at("name");
    ASSERT_EQ(o.at("name").get<std::string>(), name);
    const Eigen::MatrixXd A = to_matrix(c.at("A")), B = to_matrix(c.at("B"));
    const Eigen::MatrixXd Q = to_matrix(c.at("Q")), R = to_matrix(c.at("R"));
    const Eigen::MatrixXd N = to_matrix(c.at("N"));
    SCOPED_TRACE(name);
    const DareSolution sol = dare(A, B, Q, R, N);
    check_solution(A, B, Q, R, N, sol);
    // K relative to max(max |K|, 1): the delay chain's K is zero (SciPy's and Octave's are
    // rounding errors of 1e-16).
    EXPECT_LE(rel_error(sol.X, to_matrix(c.at("X"))), 1e-9) << "X against SciPy";
    EXPECT_LE(rel_error(sol.K, to_matrix(c.at("K")), 1.0), 1e-9) << "K against SciPy";
    EXPECT_LE(rel_error(sol.X, to_matrix(o.at("X"))), 1e-9) << "X against Octave";
    EXPECT_LE(rel_error(sol.K, to_matrix(o.at("K")), 1.0), 1e-9) << "K against Octave";
  }
}

TEST(Dare, ResidualIsZeroOnlyAtASolution) {
  // At X = 0: AᵀXA − X − N R⁻¹ Nᵀ + Q over ‖Q‖ + ‖N R⁻¹ Nᵀ‖.
  const Eigen::MatrixXd A = (Eigen::MatrixXd(2, 2) << 1.0, 1.0, 0.0, 1.0).finished();
  const Eigen::MatrixXd B = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2) * 3.0;
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 2.0);
  const Eigen::MatrixXd N = (Eigen::MatrixXd(2, 1) << 1.0, 0.0).finished();
  const Eigen::MatrixXd NRN = N * N.transpose() / 2.0;
  EXPECT_NEAR(dare_residual(A, B, Q, R, Eigen::MatrixXd::Zero(2, 2), N),
              (Q - NRN).norm() / (Q.norm() + NRN.norm()), 1e-15);
  EXPECT_LE(dare_residual(A, B, Q, R, dare(A, B, Q, R, N).X, N), kResidualBound);
  EXPECT_THAT(message_of([&] { dare_residual(A, B, Q, R, Eigen::MatrixXd::Zero(3, 3)); }),
              HasSubstr("X must be 2x2, got 3x3"));
}

// The kind of CareError `f` throws (a test failure when it throws none or another).
std::optional<CareError::Kind> care_error_of(const std::function<void()>& f, std::string* what) {
  try {
    f();
  } catch (const CareError& e) {
    *what = e.what();
    return e.kind();
  }
  return std::nullopt;
}

TEST(Dare, RefusesAnUnstabilizablePair) {
  // The mode z = 2 is not reachable from B.
  const Eigen::MatrixXd A = (Eigen::MatrixXd(2, 2) << 2.0, 0.0, 0.0, 0.5).finished();
  const Eigen::MatrixXd B = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
  for (const double q : {1.0, 0.0}) {
    std::string what;
    const auto kind = care_error_of(
        [&] { dare(A, B, q * Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)); },
        &what);
    ASSERT_TRUE(kind.has_value()) << "q = " << q;
    EXPECT_EQ(*kind, CareError::Kind::kUnstabilizable) << what;
    EXPECT_THAT(what, HasSubstr("not stabilizable: the mode(s) 2 are not inside the unit circle"));
    EXPECT_THAT(what, HasSubstr("Change the input matrix or the model"));
  }
  // An unreachable mode on the unit circle (z = −1) is refused too.
  const Eigen::MatrixXd A1 = (Eigen::MatrixXd(2, 2) << -1.0, 0.0, 0.0, 0.5).finished();
  std::string what;
  const auto kind = care_error_of(
      [&] { dare(A1, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)); },
      &what);
  ASSERT_TRUE(kind.has_value());
  EXPECT_EQ(*kind, CareError::Kind::kUnstabilizable) << what;
}

TEST(Dare, RefusesAModeOnTheUnitCircleThatQDoesNotSee) {
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
  const double c = std::cos(0.3), s = std::sin(0.3);
  struct Case {
    const char* name;
    Eigen::MatrixXd A, B, Q;
  };
  const Case cases[] = {
      {"integrator", Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Constant(1, 1, 1.0),
       Eigen::MatrixXd::Zero(1, 1)},
      {"rotation", (Eigen::MatrixXd(2, 2) << c, s, -s, c).finished(),
       (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished(), Eigen::MatrixXd::Zero(2, 2)},
      {"sampled double integrator", (Eigen::MatrixXd(2, 2) << 1.0, 0.1, 0.0, 1.0).finished(),
       (Eigen::MatrixXd(2, 1) << 0.005, 0.1).finished(), Eigen::MatrixXd::Zero(2, 2)},
      {"z = -1 beside a weighted mode", (Eigen::MatrixXd(2, 2) << -1.0, 0.0, 0.0, 0.5).finished(),
       (Eigen::MatrixXd(2, 1) << 1.0, 1.0).finished(),
       (Eigen::MatrixXd(2, 2) << 0.0, 0.0, 0.0, 1.0).finished()},
  };
  for (const Case& k : cases) {
    std::string what;
    const auto kind = care_error_of([&] { dare(k.A, k.B, k.Q, R); }, &what);
    ASSERT_TRUE(kind.has_value()) << k.name;
    EXPECT_EQ(*kind, CareError::Kind::kImaginaryAxis) << k.name << ": " << what;
    EXPECT_THAT(what, HasSubstr("eigenvalue on the unit circle")) << k.name;
    EXPECT_THAT(what, HasSubstr("Make Q weight that mode")) << k.name;
  }
}

TEST(Dare, RefusesBadArguments) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2) * 0.5;
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(2, 1);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
  EXPECT_THAT(message_of([&] { dare(Eigen::MatrixXd::Zero(2, 3), B, Q, R); }),
              HasSubstr("A must be square, got 2x3"));
  EXPECT_THAT(message_of([&] { dare(A, Eigen::MatrixXd::Ones(3, 1), Q, R); }),
              HasSubstr("B must have 2 rows, got 3x1"));
  EXPECT_THAT(message_of([&] { dare(A, B, Eigen::MatrixXd::Identity(3, 3), R); }),
              HasSubstr("Q must be 2x2, got 3x3"));
  EXPECT_THAT(message_of([&] { dare(A, B, Q, Eigen::MatrixXd::Identity(2, 2)); }),
              HasSubstr("R must be 1x1, got 2x2"));
  EXPECT_THAT(message_of([&] { dare(A, B, Q, R, Eigen::MatrixXd::Ones(2, 2)); }),
              HasSubstr("N must be 2x1 (or empty for none), got 2x2"));
  Eigen::MatrixXd bad = Q;
  bad(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message_of([&] { dare(A, B, bad, R); }), HasSubstr("NaN or infinite"));
  bad = Q;
  bad(0, 1) = 0.5;
  EXPECT_THAT(message_of([&] { dare(A, B, bad, R); }), HasSubstr("Q must be symmetric"));
  EXPECT_THAT(message_of([&] { dare(A, B, Q, -R); }),
              HasSubstr("R must be positive definite; its smallest eigenvalue is -1"));
  const Eigen::MatrixXd R2 = (Eigen::MatrixXd(2, 2) << 1.0, 2.0, 2.0, 1.0).finished();
  EXPECT_THAT(message_of([&] { dare(A, Eigen::MatrixXd::Ones(2, 2), Q, R2); }),
              HasSubstr("R must be positive definite"));
  EXPECT_THROW(dare(A, B, Q, -R), InvalidArgument);
}

}  // namespace dare_test
}  // namespace
}  // namespace smc::linalg
