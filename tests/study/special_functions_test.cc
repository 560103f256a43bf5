// The regularized incomplete beta function against its closed forms (I_x(a, 1) = x^a,
// I_x(1, b) = 1 − (1 − x)^b, the arcsine law, the symmetry I_x(a, b) = 1 − I_{1−x}(b, a)), and
// Student's t against its closed forms for 1, 2, 3 and 4 degrees of freedom, far tails, the
// normal limit and SciPy's values (tests/data/spearman_scipy.json).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/study/sampling.h>
#include <smc/study/special_functions.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "support/expect.h"

namespace smc::study {
namespace {
namespace special_functions_test {

using ::testing::HasSubstr;

// |got − want| within rel of |want| plus `absolute` (by default 1e-300, for values that
// underflow; a closed form that subtracts from 1/2 is itself only good to about 1e-16).
void expect_relative(double got, double want, double rel, const std::string& what,
                     double absolute = 1e-300) {
  EXPECT_LE(std::abs(got - want), rel * std::abs(want) + absolute)
      << what << ": got " << got << ", want " << want;
}

TEST(IncompleteBeta, MatchesItsClosedForms) {
  constexpr double pi = std::numbers::pi;
  // Dyadic x, so that 1 − x is exact and the symmetry compares like with like.
  for (const double x : {std::ldexp(1.0, -40), 1.0 / 1024.0, 0.03125, 0.1875, 0.5, 0.765625,
                         0.9990234375, 1.0 - std::ldexp(1.0, -30)}) {
    const double y = 1.0 - x;
    for (const double a : {0.3, 1.0, 2.5, 17.0, 400.0}) {
      // The rounding of a ln x in the exponent grows with a.
      const double rel = 1e-13 + 1e-15 * a;
      expect_relative(regularized_incomplete_beta(a, 1.0, x), std::pow(x, a), rel, "x^a");
      // 1 − (1 − x)^a = −expm1(a log1p(−x)), without cancellation.
      expect_relative(regularized_incomplete_beta(1.0, a, x), -std::expm1(a * std::log1p(-x)), rel,
                      "1 - (1-x)^b");
      for (const double b : {0.5, 3.0, 60.0}) {
        EXPECT_NEAR(regularized_incomplete_beta(a, b, x) + regularized_incomplete_beta(b, a, y),
                    1.0, 1e-13)
            << a << " " << b << " " << x;
      }
    }
    // The arcsine law: I_x(1/2, 1/2) = (2/π) asin √x, written on the smaller of x and 1 − x
    // (asin is ill-conditioned near 1); I_x(2, 2) = 3x² − 2x³.
    const double arcsine =
        x <= 0.5 ? 2.0 / pi * std::asin(std::sqrt(x)) : 1.0 - 2.0 / pi * std::asin(std::sqrt(y));
    expect_relative(regularized_incomplete_beta(0.5, 0.5, x), arcsine, 1e-13, "arcsine");
    expect_relative(regularized_incomplete_beta(2.0, 2.0, x), x * x * (3.0 - 2.0 * x), 1e-13,
                    "3x^2 - 2x^3");
  }
  // The ends, and a symmetric beta's median (to the rounding of log B(a, a), about 1e-16 a).
  EXPECT_EQ(regularized_incomplete_beta(3.0, 4.0, 0.0), 0.0);
  EXPECT_EQ(regularized_incomplete_beta(3.0, 4.0, 1.0), 1.0);
  for (const double a : {0.5, 4.0, 1e3, 1e6}) {
    EXPECT_NEAR(regularized_incomplete_beta(a, a, 0.5), 0.5, 1e-15 + 1e-15 * a) << a;
  }
}

TEST(IncompleteBeta, RefusesBadArguments) {
  EXPECT_THAT(test::message_of([] { regularized_incomplete_beta(0.0, 1.0, 0.5); }),
              HasSubstr("a = 0 must be a positive finite number"));
  EXPECT_THAT(test::message_of([] { regularized_incomplete_beta(1.0, -1.0, 0.5); }),
              HasSubstr("b = -1"));
  EXPECT_THAT(test::message_of([] { regularized_incomplete_beta(1.0, 1.0, 1.5); }),
              HasSubstr("x = 1.5 must lie in [0, 1]"));
  EXPECT_THROW(regularized_incomplete_beta(1.0, 1.0, std::nan("")), InvalidArgument);
  EXPECT_THROW(regularized_incomplete_beta(std::numeric_limits<double>::infinity(), 1.0, 0.5),
               InvalidArgument);
}

TEST(StudentT, MatchesItsClosedForms) {
  constexpr double pi = std::numbers::pi;
  for (const double t : {-50.0, -4.0, -1.3, -0.2, 0.0, 0.01, 0.7, 2.0, 9.0, 1e3}) {
    // dof 1: Cauchy; 2: 1/2 + t / (2 √(2 + t²)); 3 and 4: Wikipedia's "Student's
    // t-distribution", the CDF for small degrees of freedom.
    expect_relative(student_t_cdf(t, 1.0), 0.5 + std::atan(t) / pi, 1e-13, "dof 1", 1e-15);
    expect_relative(student_t_cdf(t, 2.0), 0.5 + t / (2.0 * std::sqrt(2.0 + t * t)), 1e-13, "dof 2",
                    1e-15);
    const double u = t / std::sqrt(3.0);
    expect_relative(student_t_cdf(t, 3.0), 0.5 + (u / (1.0 + u * u) + std::atan(u)) / pi, 1e-13,
                    "dof 3", 1e-15);
    const double w = 1.0 + t * t / 4.0;
    expect_relative(student_t_cdf(t, 4.0),
                    0.5 + 3.0 / 8.0 * t / std::sqrt(w) * (1.0 - t * t / (12.0 * w)), 1e-13, "dof 4",
                    1e-15);
    // The two-sided tail is the CDF's twice.
    expect_relative(student_t_two_sided(t, 7.5), 2.0 * student_t_cdf(-std::abs(t), 7.5), 1e-13,
                    "two-sided");
  }
  // Far tails keep their digits: Cauchy's P(|T| ≥ t) = (2/π) atan(1/t).
  for (const double t : {1e4, 1e8, 1e15}) {
    expect_relative(student_t_two_sided(t, 1.0), 2.0 / pi * std::atan(1.0 / t), 1e-12, "tail");
    expect_relative(student_t_cdf(-t, 1.0), std::atan(1.0 / t) / pi, 1e-12, "lower tail");
  }
  EXPECT_EQ(student_t_two_sided(0.0, 5.0), 1.0);
  EXPECT_EQ(student_t_two_sided(std::numeric_limits<double>::infinity(), 5.0), 0.0);
  EXPECT_EQ(student_t_cdf(-std::numeric_limits<double>::infinity(), 5.0), 0.0);
  EXPECT_EQ(student_t_cdf(std::numeric_limits<double>::infinity(), 5.0), 1.0);
}

TEST(StudentT, TendsToTheNormalForManyDegreesOfFreedom) {
  // The t CDF is Φ(t) − φ(t)(t + t³)/(4 dof) + O(dof⁻²): within 1e-6 at dof = 1e6, and the
  // continued fraction converges for the degrees of freedom of a 10⁹-sample study.
  for (const double dof : {1e6, 1e9}) {
    for (const double t : {-3.0, -1.0, 0.5, 2.0}) {
      EXPECT_NEAR(student_t_cdf(t, dof), normal_cdf(t), 1e-6) << dof << " " << t;
    }
  }
}

TEST(StudentT, MatchesSciPy) {
  std::ifstream in(std::string(SMC_TEST_DATA_DIR) + "/spearman_scipy.json");
  ASSERT_TRUE(in) << "cannot open spearman_scipy.json in " << SMC_TEST_DATA_DIR;
  const nlohmann::json data = nlohmann::json::parse(in);
  ASSERT_GT(data.at("student_t").size(), 50u);
  for (const nlohmann::json& c : data.at("student_t")) {
    const double t = c.at("t"), dof = c.at("dof");
    const std::string what = "t = " + std::to_string(t) + ", dof = " + std::to_string(dof);
    // lgamma's rounding grows with the degrees of freedom: 1e-12 relative at dof = 1e4.
    expect_relative(student_t_cdf(t, dof), c.at("cdf"), 1e-11, what);
    expect_relative(student_t_two_sided(t, dof), c.at("two_sided"), 1e-11, what);
  }
}

TEST(StudentT, RefusesBadArguments) {
  EXPECT_THAT(test::message_of([] { student_t_cdf(1.0, 0.0); }),
              HasSubstr("the degrees of freedom = 0 must be a positive finite number"));
  EXPECT_THAT(test::message_of([] { student_t_two_sided(std::nan(""), 3.0); }),
              HasSubstr("t is NaN"));
}

}  // namespace special_functions_test
}  // namespace
}  // namespace smc::study
