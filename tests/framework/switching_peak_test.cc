// What a law's switching gain is worth at the actuator (LawDesign::switching_peak), checked
// against the law's own ψ through (G B)⁻¹ on the paper's aircraft: no input ever exceeds the
// figure, and some s reaches it.

#include <gtest/gtest.h>

#include <smc/core/design.h>
#include <smc/core/law_design.h>
#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <smc/designers/lqr.h>
#include <random>
#include "support/aircraft_model.h"

namespace smc {
namespace {
namespace switching_peak_test {

Design design_with(const ReachingLaw& law) {
  const LinearModel m = test::aircraft_model();
  return design_controller(m, LqrDesigner(Eigen::MatrixXd::Identity(8, 8)), law, DesignOptions{});
}

// (G B)⁻¹ ψ(s) with the hard sign: the law's switching term at the inputs.
Eigen::VectorXd switching_input(const Design& d, const ReachingLaw& law, const Eigen::VectorXd& s) {
  const auto hard = make_no_smoothing();
  Eigen::VectorXd psi(s.size());
  law.psi(s, *hard, psi);
  return (d.surface.G * d.model.B).inverse() * psi;
}

TEST(SwitchingPeak, TheUnitVectorLawNeverExceedsItAndReachesIt) {
  const double rho = 10.0;
  const auto law = make_unit_vector_reaching(Eigen::Vector2d(-3.0, -3.0).asDiagonal(), rho);
  const Design d = design_with(*law);
  ASSERT_TRUE(d.law.switching_peak);
  const Eigen::VectorXd peak = *d.law.switching_peak;
  ASSERT_EQ(peak.size(), 2);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  Eigen::VectorXd largest = Eigen::VectorXd::Zero(2);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::VectorXd s = Eigen::Vector2d(normal(rng), normal(rng));
    largest = largest.cwiseMax(switching_input(d, *law, s).cwiseAbs());
  }
  for (Eigen::Index i = 0; i < 2; ++i) {
    EXPECT_LE(largest(i), peak(i) * (1.0 + 1e-12)) << i;
    EXPECT_GT(largest(i), 0.99 * peak(i)) << i;  // random directions come close
    // P1 s along row i of (G B)⁻¹ makes the unit vector the maximizer: the peak exactly.
    const Eigen::MatrixXd W = (d.surface.G * d.model.B).inverse();
    const Eigen::VectorXd s = d.law.matrix("P1").inverse() * W.row(i).transpose();
    EXPECT_NEAR(std::abs(switching_input(d, *law, s)(i)), peak(i), 1e-12 * peak(i)) << i;
  }
}

TEST(SwitchingPeak, TheRelayLawsPeakAtTheWorstSignPattern) {
  const Eigen::Vector2d k(0.7, 2.5);
  for (const auto& law :
       {make_constant_rate_reaching(k), make_exponential_reaching(k, Eigen::Vector2d(1.0, 2.0))}) {
    const Design d = design_with(*law);
    ASSERT_TRUE(d.law.switching_peak) << law->name();
    Eigen::VectorXd largest = Eigen::VectorXd::Zero(2);
    for (const double a : {-1.0, 1.0}) {
      for (const double b : {-1.0, 1.0}) {
        largest = largest.cwiseMax(switching_input(d, *law, Eigen::Vector2d(a, b)).cwiseAbs());
      }
    }
    EXPECT_LT((largest - *d.law.switching_peak).norm(), 1e-12 * largest.norm()) << law->name();
  }
}

TEST(SwitchingPeak, ALawThatGrowsWithSHasNone) {
  EXPECT_FALSE(
      design_with(*make_power_rate_reaching(Eigen::Vector2d(1.0, 1.0), 0.5)).law.switching_peak);
  EXPECT_FALSE(design_with(*make_super_twisting_reaching(Eigen::Vector2d(1.0, 1.0),
                                                         Eigen::Vector2d(1.0, 1.0)))
                   .law.switching_peak);
}

}  // namespace switching_peak_test
}  // namespace
}  // namespace smc
