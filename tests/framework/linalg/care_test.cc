// Tests of linalg::care (Schur method + Newton refinement) by residuals, invariants, a closed
// form, real plants, and every documented error.
//
// Tolerance: the normalized residual of care.h,
//   ‖AᵀX + XA − XGX + Q‖_F / (‖Q‖_F + 2‖A‖_F‖X‖_F + ‖G‖_F‖X‖_F²),
// recomputed here independently.
// - With refinement run to the rounding floor (residual_tolerance = 0) it must be
//   ≤ kResidualC · n · ε, kResidualC = 1: the worst observed over the cases below and a sweep of
//   2250 random systems with n ≤ 8 is 0.33 · n · ε (n = 3), for n ≥ 12 it is ≤ 0.01 · n · ε.
// - With the default options Newton stops once the residual is below
//   CareOptions::residual_tolerance = 1e-13, so only that bound is promised (the Schur solution
//   alone reached 161 · n · ε for a 2-state case in the sweep: seed 49 below).

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/linalg/care.h>
#include <support/expect.h>
#include <support/json_matrix.h>
#include <support/random.h>
#include <support/schur_checks.h>
#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include "support/reference.h"

namespace smc::linalg {
namespace {
namespace care_test {

using smc::test::message_of;
using smc::test::randn;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kResidualC = 1.0;
constexpr double kDefaultTolerance = 1e-13;  // CareOptions{}.residual_tolerance

CareOptions refine_to_floor() {
  CareOptions o;
  o.residual_tolerance = 0.0;
  return o;
}

// Recomputed from the definition in care.h, without calling care_residual().
double residual_of(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                   const Eigen::MatrixXd& R, const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd G = B * smc::test::ref::inverse(R) * B.transpose();
  const Eigen::MatrixXd res = A.transpose() * X + X * A - X * G * X + Q;
  const double denom = Q.norm() + 2.0 * A.norm() * X.norm() + G.norm() * X.squaredNorm();
  return res.norm() / denom;
}

double max_real(const Eigen::VectorXcd& v) {
  return v.real().maxCoeff();
}

// Checks every property of a stabilizing solution, the residual against `bound`; returns the
// residual / (n ε).
double check_solution(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                      const Eigen::MatrixXd& R, const CareSolution& sol, double bound) {
  const Eigen::Index n = A.rows();
  const double nd = static_cast<double>(n);
  EXPECT_EQ(sol.X.rows(), n);
  EXPECT_EQ(sol.X.cols(), n);
  EXPECT_EQ(sol.K.rows(), B.cols());
  EXPECT_EQ(sol.K.cols(), n);
  const double res = residual_of(A, B, Q, R, sol.X);
  EXPECT_LE(res, bound);
  // The reported residual is the same quantity.
  EXPECT_NEAR(sol.residual, res, 10.0 * nd * kEps);
  EXPECT_NEAR(care_residual(A, B, Q, R, sol.X), res, 10.0 * nd * kEps);
  // Symmetric and positive semidefinite.
  EXPECT_LE((sol.X - sol.X.transpose()).norm(), nd * kEps * sol.X.norm());
  const Eigen::VectorXd ev = smc::test::ref::symmetric_eigenvalues(sol.X);
  EXPECT_GE(ev.minCoeff(), -100.0 * nd * kEps * sol.X.norm());
  // K = R⁻¹ Bᵀ X.
  EXPECT_LE((R * sol.K - B.transpose() * sol.X).norm(),
            100.0 * nd * kEps * (R.norm() * sol.K.norm() + B.norm() * sol.X.norm()));
  // A − B K Hurwitz (eigenvalues computed here, independently of closed_loop_poles).
  const Eigen::MatrixXd closed = A - B * sol.K;
  const Eigen::VectorXcd poles = smc::test::ref::eigenvalues(closed);
  EXPECT_LT(max_real(poles), 0.0);
  EXPECT_EQ(sol.closed_loop_poles.size(), n);
  EXPECT_NEAR(max_real(sol.closed_loop_poles), max_real(poles),
              1e-8 * std::max(1.0, closed.norm()));
  for (Eigen::Index i = 1; i < sol.closed_loop_poles.size(); ++i) {
    EXPECT_LE(sol.closed_loop_poles(i - 1).real(), sol.closed_loop_poles(i).real());
  }
  return res / (nd * kEps);
}

struct System {
  Eigen::MatrixXd A, B, Q, R;
};

// A = 1.5/√n · randn − shift·I (spectrum in a disc of radius ≈ 1.5 around −shift, so with a
// small shift it straddles the imaginary axis), B = randn, Q = CᵀC with C p×n (p = n/3: PSD
// and singular) plus 0.1 I when definite, R = WᵀW + I.
System random_system(int n, int m, bool q_definite, double shift, unsigned seed) {
  std::mt19937 gen(seed);
  System s;
  s.A = randn(gen, n, n) * (1.5 / std::sqrt(static_cast<double>(n))) -
        shift * Eigen::MatrixXd::Identity(n, n);
  s.B = randn(gen, n, m);
  const int p = q_definite ? n : std::max(1, n / 3);
  const Eigen::MatrixXd C = randn(gen, p, n);
  s.Q = C.transpose() * C;
  if (q_definite) s.Q += 0.1 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd W = randn(gen, m, m);
  s.R = W.transpose() * W + Eigen::MatrixXd::Identity(m, m);
  return s;
}

struct RandomCase {
  int n;
  int m;
  bool q_definite;
  double shift;
  unsigned seed;
};

void PrintTo(const RandomCase& c, std::ostream* os) {
  *os << "n=" << c.n << " m=" << c.m << (c.q_definite ? " Q≻0" : " Q⪰0") << " shift=" << c.shift
      << " seed=" << c.seed;
}

class CareRandom : public ::testing::TestWithParam<RandomCase> {};

TEST_P(CareRandom, StabilizingSolutionWithSmallResidual) {
  const RandomCase c = GetParam();
  const System s = random_system(c.n, c.m, c.q_definite, c.shift, c.seed);
  const double nd = static_cast<double>(c.n);
  ASSERT_GT(max_real(smc::test::ref::eigenvalues(s.A)), 0.0)
      << "the case should have an unstable mode";
  if (c.q_definite) {
    ASSERT_GT(smc::test::ref::symmetric_eigenvalues(s.Q).minCoeff(), 0.0);
  } else {
    ASSERT_LT(smc::test::ref::symmetric_eigenvalues(s.Q).minCoeff(), 1e-10 * s.Q.norm())
        << "the case should have a singular Q";
  }

  const CareSolution refined = care(s.A, s.B, s.Q, s.R, refine_to_floor());
  const double worst = check_solution(s.A, s.B, s.Q, s.R, refined, kResidualC * nd * kEps);
  RecordProperty("residual_over_n_eps", std::to_string(worst));
  EXPECT_LE(refined.newton_steps, CareOptions{}.max_newton_steps);
  if (c.q_definite) {
    // Q ≻ 0 makes X ≻ 0.
    EXPECT_GT(smc::test::ref::symmetric_eigenvalues(refined.X).minCoeff(), 0.0);
  }

  const CareSolution plain = care(s.A, s.B, s.Q, s.R);
  check_solution(s.A, s.B, s.Q, s.R, plain, std::max(kDefaultTolerance, kResidualC * nd * kEps));
  // Refinement only ever lowers the residual.
  EXPECT_LE(refined.residual, plain.residual);
  if (c.n <= 30) {  // (runtime)
    CareOptions none;
    none.max_newton_steps = 0;
    const CareSolution schur_only = care(s.A, s.B, s.Q, s.R, none);
    EXPECT_EQ(schur_only.newton_steps, 0);
    EXPECT_LE(plain.residual, schur_only.residual);
  }
}

// Single-input systems with many unstable modes have ‖X‖ growing exponentially with their
// number (at n = 60, m = 1 without a shift U11 is singular to 1e-16: ill-posed in double
// precision), so those cases are shifted to keep about 7 unstable modes.
INSTANTIATE_TEST_SUITE_P(
    Sizes, CareRandom,
    ::testing::Values(RandomCase{2, 1, true, 0.0, 49}, RandomCase{3, 2, true, 0.0, 2},
                      RandomCase{5, 1, false, 0.0, 3}, RandomCase{8, 3, true, 0.0, 4},
                      RandomCase{12, 2, false, 0.0, 5}, RandomCase{20, 4, true, 0.0, 6},
                      RandomCase{30, 6, false, 0.0, 7}, RandomCase{30, 1, false, 0.8, 13},
                      RandomCase{45, 3, true, 0.0, 8}, RandomCase{60, 1, false, 1.0, 9},
                      RandomCase{60, 6, true, 0.0, 10}, RandomCase{60, 6, false, 0.0, 11}),
    [](const ::testing::TestParamInfo<RandomCase>& info) {
      std::string name = "n";
      name += std::to_string(info.param.n);
      name += "m";
      name += std::to_string(info.param.m);
      name += info.param.q_definite ? "QPD" : "QPSD";
      return name;
    });

TEST(Care, SweepOfSmallSystems) {
  int solved = 0;
  double worst = 0.0;
  for (int n = 2; n <= 6; ++n) {
    for (int m = 1; m <= 2; ++m) {
      for (unsigned seed = 1; seed <= 40; ++seed) {
        SCOPED_TRACE("n=" + std::to_string(n) + " m=" + std::to_string(m) +
                     " seed=" + std::to_string(seed));
        const System s = random_system(n, m, seed % 2 == 1, 0.0, seed);
        const double nd = static_cast<double>(n);
        const CareSolution refined = care(s.A, s.B, s.Q, s.R, refine_to_floor());
        worst =
            std::max(worst, check_solution(s.A, s.B, s.Q, s.R, refined, kResidualC * nd * kEps));
        const CareSolution plain = care(s.A, s.B, s.Q, s.R);
        check_solution(s.A, s.B, s.Q, s.R, plain,
                       std::max(kDefaultTolerance, kResidualC * nd * kEps));
        ++solved;
      }
    }
  }
  EXPECT_EQ(solved, 400);
  RecordProperty("worst_residual_over_n_eps", std::to_string(worst));
}

TEST(Care, ScalarClosedForm) {
  // a x + x a − x² b²/r + q = 0, stabilizing root x = (a + √(a² + b² q / r)) r / b².
  // For a < 0 the numerically stable equivalent q / (√(a² + b² q / r) − a) is used.
  const double cases[][4] = {{1.0, 1.0, 1.0, 1.0},   {-2.0, 0.5, 3.0, 0.25}, {3.0, 2.0, 0.0, 1.0},
                             {-1.0, 1.0, 0.0, 2.0},  {0.0, 1.0, 4.0, 1.0},   {-50.0, 0.1, 2.0, 7.0},
                             {1e3, 10.0, 1e-3, 1e2}, {0.5, -3.0, 1.0, 0.01}};
  for (const auto& c : cases) {
    const double a = c[0], b = c[1], q = c[2], r = c[3];
    SCOPED_TRACE("a=" + std::to_string(a) + " b=" + std::to_string(b) + " q=" + std::to_string(q) +
                 " r=" + std::to_string(r));
    const double root = std::sqrt(a * a + b * b * q / r);
    const double expected = a >= 0 ? (a + root) * r / (b * b) : q / (root - a);
    const CareSolution sol =
        care(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
             Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
    EXPECT_NEAR(sol.X(0, 0), expected, 1e-13 * std::max(1.0, std::abs(expected)));
    EXPECT_NEAR(sol.K(0, 0), b * expected / r, 1e-13 * std::max(1.0, std::abs(b * expected / r)));
    // Closed loop a − b k = −√(a² + b² q / r).
    EXPECT_NEAR(sol.closed_loop_poles(0).real(), -root, 1e-12 * std::max(1.0, root));
    EXPECT_EQ(sol.closed_loop_poles(0).imag(), 0.0);
  }
}

TEST(Care, DiagonalSystemDecouplesIntoScalarProblems) {
  // Independent scalar problems: X is diagonal with the scalar closed forms on the diagonal.
  const Eigen::Vector4d a(1.0, -1.0, 2.5, -0.2);
  const Eigen::Vector4d q(1.0, 2.0, 0.5, 3.0);
  const Eigen::MatrixXd A = a.asDiagonal();
  const Eigen::MatrixXd Q = q.asDiagonal();
  const Eigen::MatrixXd B = Eigen::MatrixXd::Identity(4, 4);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(4, 4);
  const CareSolution sol = care(A, B, Q, R);
  for (int i = 0; i < 4; ++i) {
    const double root = std::sqrt(a(i) * a(i) + q(i));
    const double expected = a(i) >= 0 ? a(i) + root : q(i) / (root - a(i));
    EXPECT_NEAR(sol.X(i, i), expected, 1e-13 * expected);
    for (int j = 0; j < 4; ++j) {
      if (j != i) {
        EXPECT_NEAR(sol.X(i, j), 0.0, 1e-13);
      }
    }
  }
}

TEST(Care, EdwardsSpurgeonPlantsWithIdentityWeights) {
  const nlohmann::json data = test::load_json("es_plants.json");
  ASSERT_GE(data["plants"].size(), 5u);
  double worst = 0.0;
  for (const auto& [name, plant] : data["plants"].items()) {
    SCOPED_TRACE(name);
    const Eigen::MatrixXd A = test::to_matrix(plant["A"]);
    const Eigen::MatrixXd B = test::to_matrix(plant["B"]);
    ASSERT_EQ(A.rows(), B.rows());
    const Eigen::Index n = A.rows();
    const Eigen::Index m = B.cols();
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(m, m);
    // Stabilizability by the PBH rank test, computed here.
    bool stabilizable = true;
    const Eigen::VectorXcd eig = smc::test::ref::eigenvalues(A);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (eig(i).real() < 0) continue;
      Eigen::MatrixXcd pbh(n, n + m);
      pbh << A.cast<std::complex<double>>() - eig(i) * Eigen::MatrixXcd::Identity(n, n),
          B.cast<std::complex<double>>();
      const Eigen::VectorXd sv = smc::test::ref::singular_values(pbh);
      if (sv(n - 1) < 1e-10 * sv(0)) stabilizable = false;
    }
    if (!stabilizable) {
      try {
        care(A, B, Q, R);
        ADD_FAILURE() << "unstabilizable plant accepted";
      } catch (const CareError& e) {
        EXPECT_EQ(e.kind(), CareError::Kind::kUnstabilizable);
      }
      continue;
    }
    const double nd = static_cast<double>(n);
    const CareSolution sol = care(A, B, Q, R, refine_to_floor());
    worst = std::max(worst, check_solution(A, B, Q, R, sol, kResidualC * nd * kEps));
    check_solution(A, B, Q, R, care(A, B, Q, R),
                   std::max(kDefaultTolerance, kResidualC * nd * kEps));
    // Q = I ≻ 0: X ≻ 0.
    EXPECT_GT(smc::test::ref::symmetric_eigenvalues(sol.X).minCoeff(), 0.0);
  }
  RecordProperty("worst_residual_over_n_eps", std::to_string(worst));
}

// The stabilizing solution refined by Newton-Kleinman in long double, each Lyapunov step solved
// through the Kronecker form: an oracle independent of care()'s Schur method (X0 only has to
// be stabilizing and close).
Eigen::MatrixXd long_double_solution(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                     const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                     const Eigen::MatrixXd& X0) {
  using MatL = test::ref::MatrixXld;
  using VecL = test::ref::VectorXld;
  const Eigen::Index n = A.rows();
  const MatL AL = A.cast<long double>();
  const MatL BL = B.cast<long double>();
  const MatL G = BL * test::ref::inverse(MatL(R.cast<long double>())) * BL.transpose();
  const MatL QL = Q.cast<long double>();
  const MatL I = MatL::Identity(n, n);
  MatL X = X0.cast<long double>();
  for (int step = 0; step < 4; ++step) {
    // (A − G X)ᵀ Xn + Xn (A − G X) = −(Q + X G X).
    const MatL Ac = AL - G * X;
    const MatL rhs = -(QL + X * G * X);
    MatL kron(n * n, n * n);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        kron.block(i * n, j * n, n, n) = Ac(j, i) * I;
        if (i == j) kron.block(i * n, j * n, n, n) += Ac.transpose();
      }
    }
    const VecL v = test::ref::solve(kron, Eigen::Map<const VecL>(rhs.data(), n * n));
    X = Eigen::Map<const MatL>(v.data(), n, n);
    X = (0.5L * (X + X.transpose())).eval();
  }
  return X.cast<double>();
}

// The problem `s` in state units x' = S x, S = diag(d) of powers of 2 drawn from `exponent`,
// with the first state scaled by 2^-16 and the last by 2^16.
struct ScaledStates {
  Eigen::VectorXd d;
  Eigen::MatrixXd A, B, Q;
  // The solution in the scaled units of X, the unscaled problem's: S⁻¹ X S⁻¹.
  Eigen::MatrixXd solution(const Eigen::MatrixXd& X) const {
    return d.cwiseInverse().asDiagonal() * X * d.cwiseInverse().asDiagonal();
  }
};

ScaledStates scale_states(const System& s, std::mt19937& gen,
                          std::uniform_int_distribution<int>& exponent) {
  const Eigen::Index n = s.A.rows();
  ScaledStates out;
  out.d.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) out.d(i) = std::ldexp(1.0, exponent(gen));
  out.d(0) = std::ldexp(1.0, -16);
  out.d(n - 1) = std::ldexp(1.0, 16);
  const auto S = out.d.asDiagonal();
  const auto S_inv = out.d.cwiseInverse().asDiagonal();
  out.A = S * s.A * S_inv;
  out.B = S * s.B;
  out.Q = S_inv * s.Q * S_inv;
  return out;
}

TEST(Care, BadlyScaledStatesAreSolvedAccurately) {
  // The same problems in state units scaled by powers of 2 up to 2^±16 (x' = S x): the
  // solution is S⁻¹ X S⁻¹. Balancing the Hamiltonian (and the closed loop for its poles) keeps
  // the forward error, against the long-double oracle, within 30 times that of the unscaled
  // problem plus 1e-12 (worst observed factor 8; without balancing the errors of such scaled
  // problems were typically 10⁵ times larger, and some solves failed). A property of the Schur
  // method, so both solves use it (CareMethod::kAuto may take the SDA for one and not the other,
  // and the bound compares like with like).
  CareOptions schur;
  schur.method = CareMethod::kSchur;
  std::mt19937 gen(31);
  std::uniform_int_distribution<int> exponent(-16, 16);
  double worst = 0.0;
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 3 + trial % 5;
    const int m = 1 + trial % 2;
    SCOPED_TRACE("trial=" + std::to_string(trial) + " n=" + std::to_string(n));
    const System s = random_system(n, m, true, 0.0, 100 + static_cast<unsigned>(trial));
    const Eigen::MatrixXd X0 = care(s.A, s.B, s.Q, s.R, schur).X;
    const Eigen::MatrixXd X = long_double_solution(s.A, s.B, s.Q, s.R, X0);
    const double unscaled_error = (X0 - X).norm() / X.norm();
    const ScaledStates scaled = scale_states(s, gen, exponent);
    const Eigen::VectorXd& d = scaled.d;
    const Eigen::MatrixXd &A = scaled.A, &B = scaled.B, &Q = scaled.Q;
    const CareSolution sol = care(A, B, Q, s.R, schur);
    const Eigen::MatrixXd expected = scaled.solution(X);
    const double error = (sol.X - expected).norm() / expected.norm();
    EXPECT_LE(error, 1e-12 + 30.0 * unscaled_error) << "unscaled error " << unscaled_error;
    worst = std::max(worst, error / (1e-12 + unscaled_error));
    EXPECT_LE(residual_of(A, B, Q, s.R, sol.X), std::max(kDefaultTolerance, kResidualC * n * kEps));
    // The closed loop S (A − B K) S⁻¹ in the well-scaled units, with Eigen's (unbalanced)
    // solver: Hurwitz, with the reported poles.
    const Eigen::MatrixXd closed = d.cwiseInverse().asDiagonal() * (A - B * sol.K) * d.asDiagonal();
    const Eigen::VectorXcd poles = smc::test::ref::eigenvalues(closed);
    EXPECT_LT(max_real(poles), 0.0);
    EXPECT_LE(smc::test::eigenvalue_distance(poles, sol.closed_loop_poles), 1e-8 * closed.norm());
  }
  RecordProperty("worst_error_over_unscaled_error", std::to_string(worst));
}

// The default method on the scaled problems of the test above: whichever method kAuto takes
// (the SDA with its symplectic scaling, or the Schur method), its forward error against the
// long-double oracle is within 10 times the Schur method's on the same problem, plus 1e-13.
TEST(Care, DefaultMethodIsAsAccurateAsSchurOnBadlyScaledStates) {
  CareOptions schur;
  schur.method = CareMethod::kSchur;
  std::mt19937 gen(31);
  std::uniform_int_distribution<int> exponent(-16, 16);
  int sda = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 3 + trial % 5;
    const int m = 1 + trial % 2;
    SCOPED_TRACE("trial=" + std::to_string(trial) + " n=" + std::to_string(n));
    const System s = random_system(n, m, true, 0.0, 100 + static_cast<unsigned>(trial));
    const Eigen::MatrixXd X =
        long_double_solution(s.A, s.B, s.Q, s.R, care(s.A, s.B, s.Q, s.R, schur).X);
    const ScaledStates scaled = scale_states(s, gen, exponent);
    const Eigen::MatrixXd expected = scaled.solution(X);
    const CareSolution automatic = care(scaled.A, scaled.B, scaled.Q, s.R);
    const CareSolution reference = care(scaled.A, scaled.B, scaled.Q, s.R, schur);
    const double error = (automatic.X - expected).norm() / expected.norm();
    const double schur_error = (reference.X - expected).norm() / expected.norm();
    EXPECT_LE(error, 1e-13 + 10.0 * schur_error) << care_method_name(automatic.method);
    if (automatic.method == CareMethod::kSda) ++sda;
  }
  RecordProperty("sda_trials", std::to_string(sda));
}

TEST(Care, OptimalCostIsBelowThatOfAnotherStabilizingGain) {
  // xᵀ X x is the optimal cost: for any stabilizing K', the cost matrix P' of
  // (A − BK')ᵀP' + P'(A − BK') + Q + K'ᵀRK' = 0 satisfies P' ⪰ X. P' via the Kronecker form.
  std::mt19937 gen(42);
  const int n = 4, m = 2;
  const Eigen::MatrixXd A = randn(gen, n, n);
  const Eigen::MatrixXd B = randn(gen, n, m);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(m, m);
  const CareSolution sol = care(A, B, Q, R);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  int tried = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd Kp = sol.K + 0.3 * randn(gen, m, n);
    const Eigen::MatrixXd Ac = A - B * Kp;
    if (max_real(smc::test::ref::eigenvalues(Ac)) >= 0) continue;
    ++tried;
    const Eigen::MatrixXd rhs = -(Q + Kp.transpose() * R * Kp);
    Eigen::MatrixXd kron(n * n, n * n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        // vec(Acᵀ P + P Ac) = (I ⊗ Acᵀ + Acᵀ ⊗ I) vec P.
        kron.block(i * n, j * n, n, n) = Ac(j, i) * I;
        if (i == j) kron.block(i * n, j * n, n, n) += Ac.transpose();
      }
    }
    const Eigen::VectorXd vecP =
        test::ref::solve(kron, Eigen::Map<const Eigen::VectorXd>(rhs.data(), n * n));
    const Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(vecP.data(), n, n);
    const Eigen::MatrixXd diff = 0.5 * (P + P.transpose()) - sol.X;
    EXPECT_GE(smc::test::ref::symmetric_eigenvalues(diff).minCoeff(), -1e-10 * sol.X.norm());
    EXPECT_GT(diff.trace(), 0.0);
  }
  EXPECT_GT(tried, 5);
}

// ---- errors ----

TEST(CareErrors, UnstabilizablePair) {
  // Mode +1.5 is decoupled and its input row is zero.
  Eigen::MatrixXd A(2, 2);
  A << 1.5, 0.0, 0.0, -2.0;
  Eigen::MatrixXd B(2, 1);
  B << 0.0, 1.0;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
  try {
    care(A, B, Q, R);
    FAIL() << "expected CareError";
  } catch (const CareError& e) {
    EXPECT_EQ(e.kind(), CareError::Kind::kUnstabilizable);
    EXPECT_NE(std::string(e.what()).find("not stabilizable"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();  // the mode
  }
}

TEST(CareErrors, UnstabilizablePairInOtherCoordinates) {
  // The same defect hidden by a similarity: A = V diag(1.5, −1, −2, −3) V⁻¹, B = V [0; b].
  std::mt19937 gen(17);
  const Eigen::MatrixXd V = randn(gen, 4, 4) + 4.0 * Eigen::MatrixXd::Identity(4, 4);
  const Eigen::Vector4d d(1.5, -1.0, -2.0, -3.0);
  const Eigen::MatrixXd A = V * d.asDiagonal() * smc::test::ref::inverse(V);
  Eigen::MatrixXd b = randn(gen, 4, 2);
  b.row(0).setZero();
  const Eigen::MatrixXd B = V * b;
  try {
    care(A, B, Eigen::MatrixXd::Identity(4, 4), Eigen::MatrixXd::Identity(2, 2));
    FAIL() << "expected CareError";
  } catch (const CareError& e) {
    EXPECT_EQ(e.kind(), CareError::Kind::kUnstabilizable) << e.what();
  }
}

TEST(CareErrors, UncontrollableModeOnTheAxisIsUnstabilizable) {
  // An unreachable integrator (λ = 0) is not in the open left half plane.
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 0.0, 0.0, -1.0;
  Eigen::MatrixXd B(2, 1);
  B << 0.0, 1.0;
  try {
    care(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
    FAIL() << "expected CareError";
  } catch (const CareError& e) {
    EXPECT_EQ(e.kind(), CareError::Kind::kUnstabilizable) << e.what();
  }
}

TEST(CareErrors, StableUncontrollableModeIsAccepted) {
  // The same structure with the decoupled mode stable is stabilizable: no error.
  Eigen::MatrixXd A(2, 2);
  A << -1.0, 0.0, 0.0, 2.0;
  Eigen::MatrixXd B(2, 1);
  B << 0.0, 1.0;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
  const CareSolution sol = care(A, B, Q, R, refine_to_floor());
  check_solution(A, B, Q, R, sol, kResidualC * 2.0 * kEps);
  EXPECT_NEAR(sol.X(0, 0), 0.5, 1e-14);  // −1·x + x·(−1) + 1 = 0.
}

TEST(CareErrors, ImaginaryAxisHamiltonianEigenvalue) {
  // Undamped oscillator, Q = 0: the modes ±i are unobservable through Q, so the Hamiltonian
  // keeps ±i and no stabilizing solution exists, although (A, B) is controllable.
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 1.0, -1.0, 0.0;
  Eigen::MatrixXd B(2, 1);
  B << 0.0, 1.0;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(2, 2);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
  try {
    const CareSolution sol = care(A, B, Q, R);
    FAIL() << "expected CareError, got X =\n"
           << sol.X << "\npoles " << sol.closed_loop_poles.transpose();
  } catch (const CareError& e) {
    EXPECT_EQ(e.kind(), CareError::Kind::kImaginaryAxis) << e.what();
    EXPECT_NE(std::string(e.what()).find("imaginary axis"), std::string::npos) << e.what();
  }
}

TEST(CareErrors, ImaginaryAxisUncontrolledIntegrator) {
  // A = 0 (n = 1), Q = 0: the Hamiltonian [0 −b²/r; 0 0] has the double eigenvalue 0.
  try {
    care(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1),
         Eigen::MatrixXd::Ones(1, 1));
    FAIL() << "expected CareError";
  } catch (const CareError& e) {
    EXPECT_EQ(e.kind(), CareError::Kind::kImaginaryAxis) << e.what();
  }
}

TEST(CareErrors, AsymmetricQ) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd Q(2, 2);
  Q << 1.0, 0.5, 0.0, 1.0;
  const std::string msg = message_of([&] { care(A, B, Q, Eigen::MatrixXd::Identity(2, 2)); });
  EXPECT_NE(msg.find("Q must be symmetric"), std::string::npos) << msg;
  EXPECT_THROW(care(A, B, Q, Eigen::MatrixXd::Identity(2, 2)), InvalidArgument);
}

TEST(CareErrors, AsymmetricR) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd R(2, 2);
  R << 2.0, 1.0, 0.0, 2.0;
  EXPECT_THROW(care(A, B, Eigen::MatrixXd::Identity(2, 2), R), InvalidArgument);
  const std::string msg = message_of([&] { care(A, B, Eigen::MatrixXd::Identity(2, 2), R); });
  EXPECT_NE(msg.find("R must be symmetric"), std::string::npos) << msg;
}

TEST(CareErrors, RNotPositiveDefinite) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd R(2, 2);
  R << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and −1
  EXPECT_THROW(care(A, B, Q, R), InvalidArgument);
  const std::string msg = message_of([&] { care(A, B, Q, R); });
  EXPECT_NE(msg.find("R must be positive definite"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-1"), std::string::npos) << msg;  // its smallest eigenvalue
  // Singular R is not definite either.
  EXPECT_THROW(care(A, B, Q, Eigen::MatrixXd::Zero(2, 2)), InvalidArgument);
}

TEST(Care, ResidualRefusesMismatchedSizes) {
  const Eigen::MatrixXd I1 = Eigen::MatrixXd::Identity(1, 1);
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW((void)care_residual(I1, Eigen::MatrixXd::Ones(20000, 1), I1, I1, I1),
               InvalidArgument);
  EXPECT_THROW((void)care_residual(I2, I2, I2, I2, I1), InvalidArgument);
  EXPECT_THROW((void)care_residual(I2, I2, I2, I1, I2), InvalidArgument);
  // A^T X + X A - X G X + Q = 0 at A = 0, B = R = Q = I, X = I.
  EXPECT_EQ(care_residual(Eigen::MatrixXd::Zero(2, 2), I2, I2, I2, I2), 0.0);
}

TEST(Care, ResidualRefusesAnRThatIsNotPositiveDefinite) {
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd R = Eigen::Vector2d(1.0, -2.0).asDiagonal();
  try {
    (void)care_residual(Eigen::MatrixXd::Zero(2, 2), I2, I2, R, I2);
    ADD_FAILURE() << "not refused";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("care_residual: R must be positive definite; its "
                                         "smallest eigenvalue is -2"),
              std::string::npos)
        << e.what();
  }
}

TEST(CareErrors, SizeMismatch) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(3, 1);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
  EXPECT_THROW(care(Eigen::MatrixXd::Ones(3, 2), B, Q, R), InvalidArgument);
  EXPECT_THROW(care(A, Eigen::MatrixXd::Ones(2, 1), Q, R), InvalidArgument);
  EXPECT_THROW(care(A, B, Eigen::MatrixXd::Identity(2, 2), R), InvalidArgument);
  EXPECT_THROW(care(A, B, Q, Eigen::MatrixXd::Identity(2, 2)), InvalidArgument);
  EXPECT_THROW(care(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 1), Eigen::MatrixXd(0, 0), R),
               InvalidArgument);
  const std::string msg = message_of([&] { care(A, Eigen::MatrixXd::Ones(2, 1), Q, R); });
  EXPECT_NE(msg.find("B must have 3 rows, got 2x1"), std::string::npos) << msg;
  const std::string qmsg = message_of([&] { care(A, B, Eigen::MatrixXd::Identity(2, 2), R); });
  EXPECT_NE(qmsg.find("Q must be 3x3, got 2x2"), std::string::npos) << qmsg;
  const std::string rmsg = message_of([&] { care(A, B, Q, Eigen::MatrixXd::Identity(2, 2)); });
  EXPECT_NE(rmsg.find("R must be 1x1, got 2x2"), std::string::npos) << rmsg;
}

TEST(CareErrors, NonFiniteEntries) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(2, 1);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd An = A;
  An(0, 1) = nan;
  Eigen::MatrixXd Bn = B;
  Bn(1, 0) = inf;
  Eigen::MatrixXd Qn = Q;
  Qn(0, 0) = nan;
  Eigen::MatrixXd Rn = R;
  Rn(0, 0) = nan;
  EXPECT_THROW(care(An, B, Q, R), InvalidArgument);
  EXPECT_THROW(care(A, Bn, Q, R), InvalidArgument);
  EXPECT_THROW(care(A, B, Qn, R), InvalidArgument);
  EXPECT_THROW(care(A, B, Q, Rn), InvalidArgument);
  const std::string msg = message_of([&] { care(An, B, Q, R); });
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
}

}  // namespace care_test
}  // namespace
}  // namespace smc::linalg
