// Tests of make_surface: the surface record G = [K I] T and the sliding poles
// eig(A11 − A12 K), computed here with Eigen's EigenSolver (to 1e-10 relative: a well-conditioned
// random reduced system), and the overload that takes the poles from the designer.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/surface_designer.h>
#include <smc/linalg/regular_form.h>
#include <support/poles.h>
#include <support/random.h>
#include <Eigen/Eigenvalues>
#include <limits>
#include <random>
#include "support/reference.h"

namespace smc {
namespace {
namespace surface_designer_test {

using smc::test::pole_error;
using smc::test::randn;

constexpr double kEps = std::numeric_limits<double>::epsilon();

struct Case {
  linalg::RegularForm rf;
  Eigen::MatrixXd K;
};

Case random_case(unsigned seed, int n, int m) {
  std::mt19937 gen(seed);
  Case c;
  c.rf = linalg::regular_form(randn(gen, n, n), randn(gen, n, m));
  c.K = randn(gen, m, n - m);
  return c;
}

void expect_sorted(const Eigen::VectorXcd& poles) {
  for (Eigen::Index i = 1; i < poles.size(); ++i) {
    EXPECT_LE(poles(i - 1).real(), poles(i).real()) << "position " << i;
  }
}

TEST(MakeSurface, GainsAndSlidingPoles) {
  for (const auto& [n, m] : {std::pair{3, 1}, std::pair{6, 2}, std::pair{8, 2}, std::pair{12, 5}}) {
    SCOPED_TRACE("n=" + std::to_string(n) + " m=" + std::to_string(m));
    const Case c = random_case(static_cast<unsigned>(10 * n + m), n, m);
    const Surface s = make_surface("test", c.rf, c.K);
    EXPECT_EQ(s.designer, "test");
    EXPECT_EQ(s.K, c.K);
    Eigen::MatrixXd KI(m, n);
    KI << c.K, Eigen::MatrixXd::Identity(m, m);
    EXPECT_LE((s.G - KI * c.rf.T).norm(), 10 * n * kEps * KI.norm());
    const Eigen::MatrixXd Lambda1 = c.rf.A11 - c.rf.A12 * c.K;
    const Eigen::VectorXcd reference = smc::test::ref::eigenvalues(Lambda1);
    EXPECT_LE(pole_error(reference, s.sliding_poles), 1e-10 * (1.0 + Lambda1.norm()));
    expect_sorted(s.sliding_poles);
  }
}

TEST(MakeSurface, GivenSlidingPolesAreStoredSorted) {
  const Case c = random_case(3, 5, 2);
  Eigen::VectorXcd poles(3);
  poles << std::complex<double>(-1.0, 2.0), -7.0, std::complex<double>(-1.0, -2.0);
  const Surface s = make_surface("test", c.rf, c.K, poles);
  const Surface reference = make_surface("test", c.rf, c.K);
  EXPECT_EQ(s.G, reference.G);
  EXPECT_EQ(s.K, c.K);
  ASSERT_EQ(s.sliding_poles.size(), 3);
  EXPECT_EQ(s.sliding_poles(0), std::complex<double>(-7.0, 0.0));
  EXPECT_EQ(s.sliding_poles(1), std::complex<double>(-1.0, 2.0));
  EXPECT_EQ(s.sliding_poles(2), std::complex<double>(-1.0, -2.0));
  EXPECT_THROW(make_surface("test", c.rf, c.K, Eigen::VectorXcd::Zero(2)), InvalidArgument);
  EXPECT_THROW(make_surface("test", c.rf, c.K, Eigen::VectorXcd::Zero(5)), InvalidArgument);
}

}  // namespace surface_designer_test
}  // namespace
}  // namespace smc
