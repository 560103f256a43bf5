// The double-power reaching law against its closed form: with alpha1 = 1/2 and alpha2 = 3/2,
// s' = -(k1 |s|^1/2 + k2 |s|^3/2) sgn s reaches 0 from s0 at
// T(s0) = 2 / sqrt(k1 k2) atan(sqrt(s0 k2 / k1)), which stays below pi / sqrt(k1 k2) for every
// s0: fixed-time reaching.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace smc {
namespace {
namespace double_power_test {

using ::testing::HasSubstr;

std::unique_ptr<ReachingLaw> law(double k1, double k2, double a1, double a2, Eigen::Index m) {
  ParameterSet p;
  p.set("k1", k1);
  p.set("k2", k2);
  p.set("alpha1", a1);
  p.set("alpha2", a2);
  return find_component(reaching_laws(), "double_power", "reaching law").build(p, m);
}

// Time for s' = psi(s) to reach 0 from s0 > 0: RK4 with a step of at most 1e-3 of the time
// scale |s / s'| (the law is stiff far from 0 and not Lipschitz at 0), until s <= 1e-12; the
// rest, at most 2 sqrt(s) / k1 < 1e-5 s, is left out.
double reaching_time(const ReachingLaw& l, double s0) {
  const std::unique_ptr<Smoothing> exact = make_no_smoothing();
  Eigen::VectorXd psi(1);
  const auto f = [&](double v) {
    l.psi(Eigen::VectorXd::Constant(1, v), *exact, psi);
    return psi(0);
  };
  double v = s0;
  double t = 0.0;
  for (long step = 0; step < 10'000'000 && v > 1e-12; ++step) {
    const double h = std::min(1e-4, 1e-3 * v / std::abs(f(v)));
    const double k1 = f(v);
    const double k2 = f(v + 0.5 * h * k1);
    const double k3 = f(v + 0.5 * h * k2);
    const double k4 = f(v + h * k3);
    v += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += h;
  }
  return v > 1e-12 ? std::numeric_limits<double>::infinity() : t;
}

TEST(DoublePower, PsiIsTheLaw) {
  const auto l = law(2.0, 3.0, 0.4, 1.7, 2);
  const auto exact = make_no_smoothing();
  Eigen::VectorXd psi(2);
  l->psi(Eigen::Vector2d(4.0, -0.25), *exact, psi);
  EXPECT_DOUBLE_EQ(psi(0), -(2.0 * std::pow(4.0, 0.4) + 3.0 * std::pow(4.0, 1.7)));
  EXPECT_DOUBLE_EQ(psi(1), 2.0 * std::pow(0.25, 0.4) + 3.0 * std::pow(0.25, 1.7));
  l->psi(Eigen::Vector2d(0.0, 0.0), *exact, psi);
  EXPECT_EQ(psi, Eigen::Vector2d::Zero());
  EXPECT_EQ(l->Phi(), Eigen::Matrix2d::Zero());  // All of it is the nonlinear part.
}

TEST(DoublePower, ReachesInTheClosedFormTimeAndWithinTheFixedBound) {
  const double k1 = 2.0, k2 = 0.5;
  const auto l = law(k1, k2, 0.5, 1.5, 1);
  const double bound = std::numbers::pi / std::sqrt(k1 * k2);
  for (const double s0 : {0.1, 1.0, 10.0, 1e3, 1e5}) {
    const double exact = 2.0 / std::sqrt(k1 * k2) * std::atan(std::sqrt(s0 * k2 / k1));
    const double measured = reaching_time(*l, s0);
    EXPECT_NEAR(measured, exact, 2e-3) << "s0 = " << s0;
    EXPECT_LT(measured, bound) << "s0 = " << s0;
  }
}

TEST(DoublePower, TheTypedFactoryBuildsTheSameLaw) {
  const auto typed =
      make_double_power_reaching(Eigen::Vector2d(2.0, 1.0), Eigen::Vector2d(3.0, 4.0), 0.4, 1.7);
  ParameterSet p;
  p.set("k1", Eigen::VectorXd(Eigen::Vector2d(2.0, 1.0)));
  p.set("k2", Eigen::VectorXd(Eigen::Vector2d(3.0, 4.0)));
  p.set("alpha1", 0.4);
  p.set("alpha2", 1.7);
  const auto built = find_component(reaching_laws(), "double_power", "reaching law").build(p, 2);
  const auto exact = make_no_smoothing();
  Eigen::VectorXd a(2), b(2);
  typed->psi(Eigen::Vector2d(4.0, -0.25), *exact, a);
  built->psi(Eigen::Vector2d(4.0, -0.25), *exact, b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(typed->name(), "double_power");
  EXPECT_THROW((void)make_double_power_reaching(Eigen::Vector2d(1.0, 1.0), Eigen::VectorXd::Ones(3),
                                                0.5, 1.5),
               ParameterError);
}

TEST(DoublePower, ExponentsOutsideTheirRangesAreNamed) {
  try {
    (void)law(1.0, 1.0, 1.0, 1.5, 1);
    FAIL() << "alpha1 = 1 accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "alpha1");
    EXPECT_THAT(e.detail(), HasSubstr("(0, 1)"));
  }
  try {
    (void)law(1.0, 1.0, 0.5, 1.0, 1);
    FAIL() << "alpha2 = 1 accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "alpha2");
  }
  EXPECT_THROW((void)law(1.0, -1.0, 0.5, 1.5, 1), ParameterError);
}

}  // namespace double_power_test
}  // namespace
}  // namespace smc
