// Tests of the Kalman matrix and the PBH controllability test.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/linalg/ctrb.h>
#include <smc/linalg/pinv.h>
#include <support/expect.h>
#include <support/random.h>
#include <algorithm>
#include <complex>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>
#include "support/reference.h"

namespace {
namespace ctrb_test {

using smc::test::message_of;
using smc::test::randn;

using Complex = std::complex<double>;
using Eigen::Index;
using smc::InvalidArgument;
using smc::linalg::ctrb;
using smc::linalg::is_controllable;
using smc::linalg::is_stabilizable;
using smc::linalg::uncontrollable_modes;
using ::testing::HasSubstr;

Eigen::MatrixXd random_orthogonal(std::mt19937& gen, Index n) {
  return smc::test::ref::orthogonal_factor(randn(gen, n, n));
}

// (A, B) = Q (blockdiag(A1, A2), [B1; 0]) Qᵀ: the modes of A2 are uncontrollable.
struct HiddenModes {
  Eigen::MatrixXd A, B;
};

HiddenModes hide(std::mt19937& gen, const Eigen::MatrixXd& A2, Index n1, Index m) {
  const Index n = n1 + A2.rows();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  A.topLeftCorner(n1, n1) = randn(gen, n1, n1);
  A.bottomRightCorner(A2.rows(), A2.rows()) = A2;
  A.topRightCorner(n1, A2.rows()) = randn(gen, n1, A2.rows());  // coupling into A1
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, m);
  B.topRows(n1) = randn(gen, n1, m);
  const Eigen::MatrixXd Q = random_orthogonal(gen, n);
  return {Q * A * Q.transpose(), Q * B};
}

bool contains(const std::vector<Complex>& modes, Complex z, double tol) {
  return std::any_of(modes.begin(), modes.end(), [&](Complex mu) {
    return std::abs(mu - z) <= tol * std::max(1.0, std::abs(z));
  });
}

TEST(CtrbTest, KalmanMatrixHasBlocksAkB) {
  std::mt19937 gen(1);
  const Eigen::MatrixXd A = randn(gen, 5, 5);
  const Eigen::MatrixXd B = randn(gen, 5, 2);
  const Eigen::MatrixXd C = ctrb(A, B);
  ASSERT_EQ(C.rows(), 5);
  ASSERT_EQ(C.cols(), 10);
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(5, 5);
  for (Index k = 0; k < 5; ++k) {
    EXPECT_LE((C.middleCols(2 * k, 2) - power * B).norm(), 1e-12 * (power * B).norm()) << k;
    power = power * A;
  }
  EXPECT_EQ(smc::linalg::rank(C), 5);
}

TEST(CtrbTest, DecoupledRealModeIsReported) {
  std::mt19937 gen(2);
  const HiddenModes sys = hide(gen, Eigen::MatrixXd::Constant(1, 1, 3.5), 4, 2);
  const std::vector<Complex> modes = uncontrollable_modes(sys.A, sys.B);
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_NEAR(modes[0].real(), 3.5, 1e-10);
  EXPECT_EQ(modes[0].imag(), 0.0);
  EXPECT_FALSE(is_controllable(sys.A, sys.B));
  EXPECT_FALSE(is_stabilizable(sys.A, sys.B));
  // The Kalman matrix agrees: rank n − 1.
  EXPECT_EQ(smc::linalg::rank(ctrb(sys.A, sys.B), 1e-10), 4);
}

TEST(CtrbTest, DecoupledStableModeIsStabilizable) {
  std::mt19937 gen(3);
  const HiddenModes sys = hide(gen, Eigen::MatrixXd::Constant(1, 1, -2.0), 3, 1);
  const std::vector<Complex> modes = uncontrollable_modes(sys.A, sys.B);
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_NEAR(modes[0].real(), -2.0, 1e-10);
  EXPECT_FALSE(is_controllable(sys.A, sys.B));
  EXPECT_TRUE(is_stabilizable(sys.A, sys.B));
}

TEST(CtrbTest, DecoupledComplexPairIsReportedWithItsConjugate) {
  std::mt19937 gen(4);
  Eigen::Matrix2d A2;
  A2 << -1.0, 2.0, -2.0, -1.0;  // eigenvalues −1 ± 2i
  const HiddenModes sys = hide(gen, A2, 5, 2);
  const std::vector<Complex> modes = uncontrollable_modes(sys.A, sys.B);
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_TRUE(contains(modes, Complex(-1, 2), 1e-9));
  EXPECT_TRUE(contains(modes, Complex(-1, -2), 1e-9));
  EXPECT_TRUE(is_stabilizable(sys.A, sys.B));
}

// A repeated eigenvalue with two Jordan-free copies and one input: one copy cannot be reached,
// the mode is reported once.
TEST(CtrbTest, RepeatedModeWithTooFewInputsIsReportedOnce) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
  A(2, 2) = -4.0;
  const Eigen::MatrixXd b = Eigen::Vector3d(1.0, 1.0, 1.0);
  const std::vector<Complex> modes = uncontrollable_modes(A, b);
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_NEAR(modes[0].real(), 1.0, 1e-12);
  EXPECT_FALSE(is_stabilizable(A, b));
}

TEST(CtrbTest, RandomPairsAreControllable) {
  for (const Index n : {1, 2, 5, 10, 30}) {
    for (const Index m : {1, 2, 4}) {
      std::mt19937 gen(static_cast<unsigned>(10 * n + m));
      const Eigen::MatrixXd A = randn(gen, n, n);
      const Eigen::MatrixXd B = randn(gen, n, m);
      EXPECT_TRUE(uncontrollable_modes(A, B).empty()) << "n = " << n << ", m = " << m;
      EXPECT_TRUE(is_controllable(A, B));
      EXPECT_TRUE(is_stabilizable(A, B));
    }
  }
}

TEST(CtrbTest, ZeroInputReachesNothing) {
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -2.0, -3.0;  // eigenvalues −1, −2
  const std::vector<Complex> modes = uncontrollable_modes(A, Eigen::MatrixXd::Zero(2, 1));
  EXPECT_EQ(modes.size(), 2u);
  EXPECT_TRUE(contains(modes, -1.0, 1e-12));
  EXPECT_TRUE(contains(modes, -2.0, 1e-12));
}

TEST(CtrbTest, RejectsMalformedArguments) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(3, 1);
  EXPECT_THROW(uncontrollable_modes(Eigen::MatrixXd::Ones(3, 2), B), InvalidArgument);
  EXPECT_THAT(message_of([&] { uncontrollable_modes(Eigen::MatrixXd::Ones(3, 2), B); }),
              HasSubstr("A must be square"));
  EXPECT_THAT(message_of([&] { ctrb(A, Eigen::MatrixXd::Ones(2, 1)); }),
              HasSubstr("B must have 3 rows"));
  Eigen::MatrixXd bad = A;
  bad(0, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(message_of([&] { is_controllable(bad, B); }), HasSubstr("NaN or infinite"));
  EXPECT_THAT(message_of([&] { uncontrollable_modes(A, B, -1.0); }), HasSubstr("tol"));
}

}  // namespace ctrb_test
}  // namespace
