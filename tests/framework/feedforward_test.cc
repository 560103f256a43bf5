// Tests of smc::command_generator_feedforward: with u = L x + F r the closed loop
// ẋ = (A + B L) x + B F r settles at x_ss = −(A + B L)⁻¹ B F r, and H x_ss must equal r.
// Also: the steady state solves [A B; H 0] [x; u] = [0; r] (uniquely when square, with minimum
// norm otherwise), a closed form for the paper's aircraft, and the documented refusals.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/feedforward.h>
#include <smc/linalg/care.h>
#include <support/json_matrix.h>
#include <support/random.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include "support/reference.h"

namespace smc {
namespace {
namespace feedforward_test {

using smc::test::randn;

// A stabilizing linear law u = L x (LQR with identity weights).
Eigen::MatrixXd stabilizing_L(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::Index n = A.rows(), m = B.cols();
  return -linalg::care(A, B, Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Identity(m, m)).K;
}

Eigen::MatrixXd stacked_S(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                          const Eigen::MatrixXd& H) {
  const Eigen::Index n = A.rows(), m = B.cols(), p = H.rows();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n + p, n + m);
  S << A, B, H, Eigen::MatrixXd::Zero(p, m);
  return S;
}

// The closed-loop steady state for the command r holds the outputs at r.
void check_closed_loop_tracking(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::MatrixXd& H, const Eigen::MatrixXd& L,
                                const Feedforward& ff, std::mt19937& gen) {
  const Eigen::Index m = B.cols(), p = H.rows();
  ASSERT_EQ(ff.F.rows(), m);
  ASSERT_EQ(ff.F.cols(), p);
  const Eigen::MatrixXd Acl = A + B * L;
  ASSERT_LT(smc::test::ref::eigenvalues(Acl).real().maxCoeff(), 0.0);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd r = randn(gen, p, 1);
    const Eigen::VectorXd x_ss = -smc::test::ref::solve(Acl, Eigen::VectorXd(B * ff.F * r));
    EXPECT_LE((H * x_ss - r).norm(), 1e-10 * r.norm())
        << "H x_ss = " << (H * x_ss).transpose() << ", r = " << r.transpose();
    // It is the steady state the design reports, with the steady input u_ss r.
    EXPECT_LE((x_ss - ff.x_ss * r).norm(), 1e-10 * (1.0 + x_ss.norm()));
    const Eigen::VectorXd u = L * x_ss + ff.F * r;
    EXPECT_LE((u - ff.u_ss * r).norm(), 1e-10 * (1.0 + u.norm()));
  }
}

TEST(Feedforward, SquareCaseReproducesConstantCommands) {
  std::mt19937 gen(8);
  const int sizes[][2] = {{3, 1}, {5, 2}, {8, 3}, {12, 4}};
  for (const auto& size : sizes) {
    const int n = size[0], m = size[1];
    SCOPED_TRACE("n=" + std::to_string(n) + " m=p=" + std::to_string(m));
    const Eigen::MatrixXd A = randn(gen, n, n);
    const Eigen::MatrixXd B = randn(gen, n, m);
    const Eigen::MatrixXd H = randn(gen, m, n);
    const Eigen::MatrixXd L = stabilizing_L(A, B);
    const Feedforward ff = command_generator_feedforward(A, B, H, L);
    EXPECT_TRUE(ff.square);
    EXPECT_LE(ff.residual, 1e-12);
    EXPECT_EQ(ff.H, H);
    check_closed_loop_tracking(A, B, H, L, ff, gen);
    // The square system has a unique solution: compare with an independent solve.
    const Eigen::MatrixXd S = stacked_S(A, B, H);
    Eigen::MatrixXd target = Eigen::MatrixXd::Zero(n + m, m);
    target.bottomRows(m).setIdentity();
    const Eigen::MatrixXd z = smc::test::ref::solve_columns(S, target);
    EXPECT_LE((z.topRows(n) - ff.x_ss).norm(), 1e-10 * z.norm());
    EXPECT_LE((z.bottomRows(m) - ff.u_ss).norm(), 1e-10 * z.norm());
    EXPECT_LE((ff.F - (ff.u_ss - L * ff.x_ss)).norm(), 1e-12 * (1.0 + ff.F.norm()));
  }
}

TEST(Feedforward, FewerOutputsThanInputsUsesMinimumNorm) {
  std::mt19937 gen(15);
  const int sizes[][3] = {{4, 2, 1}, {6, 3, 2}, {9, 2, 1}, {10, 4, 3}};
  for (const auto& size : sizes) {
    const int n = size[0], m = size[1], p = size[2];
    SCOPED_TRACE("n=" + std::to_string(n) + " m=" + std::to_string(m) + " p=" + std::to_string(p));
    const Eigen::MatrixXd A = randn(gen, n, n);
    const Eigen::MatrixXd B = randn(gen, n, m);
    const Eigen::MatrixXd H = randn(gen, p, n);
    const Eigen::MatrixXd L = stabilizing_L(A, B);
    const Feedforward ff = command_generator_feedforward(A, B, H, L);
    EXPECT_FALSE(ff.square);
    EXPECT_LE(ff.residual, 1e-12);
    check_closed_loop_tracking(A, B, H, L, ff, gen);
    // [x_ss; u_ss] solves S z = [0; I] and is orthogonal to the null space of S (minimum norm).
    const Eigen::MatrixXd S = stacked_S(A, B, H);
    Eigen::MatrixXd z(n + m, p);
    z << ff.x_ss, ff.u_ss;
    Eigen::MatrixXd target = Eigen::MatrixXd::Zero(n + p, p);
    target.bottomRows(p).setIdentity();
    EXPECT_LE((S * z - target).norm(), 1e-12 * (1.0 + S.norm() * z.norm()));
    const Eigen::MatrixXd null_space =
        smc::test::ref::right_singular_vectors(S).rightCols(m - p);  // S has full row rank
    EXPECT_LE((null_space.transpose() * z).norm(), 1e-12 * z.norm());
    EXPECT_NEAR(ff.residual, (S * z - target).norm(), 1e-12);
  }
}

TEST(Feedforward, RankDeficientWideSystemStillGivesTheMinimumNorm) {
  // ẋ1 = 0 whatever the inputs: the first row of S = [A B; H 0] is zero, so S (4×5) has rank 3
  // and R of Sᵀ = Q R is singular; the target is still in the range of S (its first entry is 0).
  // The steady state must be the minimum-norm one, S⁺ [0; 1], computed here by an SVD.
  Eigen::MatrixXd A(3, 3);
  A << 0.0, 0.0, 0.0, 0.5, -1.0, 1.0, 0.0, 2.0, -2.0;
  Eigen::MatrixXd B(3, 2);
  B << 0.0, 0.0, 1.0, 0.0, 0.5, 1.0;
  Eigen::MatrixXd H(1, 3);
  H << 0.0, 1.0, 0.0;
  Eigen::MatrixXd L(2, 3);
  L << 0.1, -0.2, 0.3, 0.0, 0.4, -0.5;
  const Feedforward ff = command_generator_feedforward(A, B, H, L);
  EXPECT_FALSE(ff.square);
  EXPECT_LE(ff.residual, 1e-14);
  const Eigen::MatrixXd S = stacked_S(A, B, H);
  Eigen::VectorXd target = Eigen::VectorXd::Zero(4);
  target(3) = 1.0;
  const Eigen::VectorXd expected = smc::test::ref::least_squares(S, target);
  Eigen::VectorXd z(5);
  z << ff.x_ss, ff.u_ss;
  EXPECT_LE((z - expected).norm(), 1e-13 * expected.norm()) << z.transpose();
  EXPECT_LE((ff.F - (ff.u_ss - L * ff.x_ss)).norm(), 1e-15);
}

TEST(Feedforward, AircraftAltitudeClosedForm) {
  // Altitude does not enter the dynamics, so x = e_h, u = 0 holds h = 1 and is the minimum-norm
  // steady state (every null vector of [A B; H 0] has x_h = 0): F = −L e_h for any L.
  const nlohmann::json data = test::load_json("aircraft.json");
  const Eigen::MatrixXd A = test::to_matrix(data["A"]);
  const Eigen::MatrixXd B = test::to_matrix(data["B"]);
  const auto names = data["state_names"].get<std::vector<std::string>>();
  const auto h = std::find(names.begin(), names.end(), "h") - names.begin();
  ASSERT_LT(h, static_cast<long>(names.size()));
  const Eigen::Index n = A.rows();
  ASSERT_LE((A.col(h)).norm(), 0.0) << "the closed form needs h not to enter the dynamics";
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, n);
  H(0, h) = 1.0;
  const Eigen::MatrixXd L = stabilizing_L(A, B);
  const Feedforward ff = command_generator_feedforward(A, B, H, L);
  EXPECT_FALSE(ff.square);
  EXPECT_LE((ff.F + L.col(h)).norm(), 1e-10 * L.col(h).norm());
  Eigen::VectorXd e_h = Eigen::VectorXd::Zero(n);
  e_h(h) = 1.0;
  EXPECT_LE((ff.x_ss - e_h).norm(), 1e-10);
  EXPECT_LE(ff.u_ss.norm(), 1e-10);
  std::mt19937 gen(1);
  check_closed_loop_tracking(A, B, H, L, ff, gen);
}

TEST(Feedforward, ZeroAtTheOriginThrows) {
  // ẍ = −2x − 3ẋ + u, y = ẋ: Y/U = s / (s² + 3s + 2) has a zero at s = 0.
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 1.0, -2.0, -3.0;
  Eigen::MatrixXd B(2, 1);
  B << 0.0, 1.0;
  Eigen::MatrixXd H(1, 2);
  H << 0.0, 1.0;
  const Eigen::MatrixXd L = Eigen::MatrixXd::Zero(1, 2);
  EXPECT_THROW(command_generator_feedforward(A, B, H, L), DesignError);
  try {
    command_generator_feedforward(A, B, H, L);
  } catch (const DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("transmission zero at s = 0"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("residual"), std::string::npos) << e.what();
  }
  // The position output of the same plant (no zero at 0) is fine.
  H << 1.0, 0.0;
  const Feedforward ff = command_generator_feedforward(A, B, H, L);
  EXPECT_TRUE(ff.square);
  EXPECT_NEAR(ff.u_ss(0, 0), 2.0, 1e-14);  // holding x = 1 needs u = 2
}

TEST(Feedforward, ZeroAtTheOriginInAMultiInputPlantThrows) {
  // Two inputs, two outputs, the second output is the derivative of a state: G(0) singular.
  Eigen::MatrixXd A(3, 3);
  A << -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -2.0, -3.0;
  Eigen::MatrixXd B(3, 2);
  B << 1.0, 0.0, 0.0, 0.0, 0.0, 1.0;
  Eigen::MatrixXd H(2, 3);
  H << 1.0, 0.0, 0.0, 0.0, 0.0, 1.0;
  // S has two equal rows (ẋ2 = x3 and y2 = x3), so it is exactly singular: the least-squares
  // residual of the second command column is 1/√2.
  try {
    const Feedforward ff = command_generator_feedforward(A, B, H, Eigen::MatrixXd::Zero(2, 3));
    FAIL() << "expected DesignError, got F =\n" << ff.F << "\nresidual " << ff.residual;
  } catch (const DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("transmission zero at s = 0"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(std::sqrt(0.5)).substr(0, 6)),
              std::string::npos)
        << e.what();
  }
}

TEST(Feedforward, MoreOutputsThanInputsThrows) {
  std::mt19937 gen(4);
  const Eigen::MatrixXd A = randn(gen, 4, 4);
  const Eigen::MatrixXd B = randn(gen, 4, 1);
  const Eigen::MatrixXd H = randn(gen, 2, 4);
  EXPECT_THROW(command_generator_feedforward(A, B, H, Eigen::MatrixXd::Zero(1, 4)), DesignError);
}

TEST(Feedforward, SizesAndNonFinite) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Identity(3, 2);
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(1, 3);
  const Eigen::MatrixXd L = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_NO_THROW(command_generator_feedforward(A, B, H, L));
  EXPECT_THROW(command_generator_feedforward(Eigen::MatrixXd::Ones(3, 2), B, H, L),
               InvalidArgument);
  EXPECT_THROW(command_generator_feedforward(A, Eigen::MatrixXd::Ones(2, 2), H, L),
               InvalidArgument);
  EXPECT_THROW(command_generator_feedforward(A, B, Eigen::MatrixXd::Ones(1, 2), L),
               InvalidArgument);
  EXPECT_THROW(command_generator_feedforward(A, B, Eigen::MatrixXd(0, 3), L), InvalidArgument);
  EXPECT_THROW(command_generator_feedforward(A, B, H, Eigen::MatrixXd::Zero(3, 3)),
               InvalidArgument);
  try {
    command_generator_feedforward(A, B, H, Eigen::MatrixXd::Zero(3, 3));
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("L 3x3"), std::string::npos) << e.what();
  }
  Eigen::MatrixXd Hn = H;
  Hn(0, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(command_generator_feedforward(A, B, Hn, L), InvalidArgument);
  Eigen::MatrixXd Ln = L;
  Ln(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(command_generator_feedforward(A, B, H, Ln), InvalidArgument);
}

}  // namespace feedforward_test
}  // namespace
}  // namespace smc
