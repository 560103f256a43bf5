// Monte Carlo summaries: the Wilson interval against textbook values and its exact coverage,
// type-7 quantiles against values worked by hand, ranks and Spearman's correlation with ties,
// its p-value against SciPy's spearmanr (tests/data/spearman_scipy.json, made by the script
// beside it) and its Fisher interval's coverage.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/study/statistics.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <vector>

#include "support/expect.h"

namespace smc::study {
namespace {
namespace statistics_test {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(StatisticsWilson, MatchesTextbookValues) {
  // 81 of 263 at 95 %: [0.2553, 0.3662] (computed by hand from the score formula in Python).
  const Interval a = wilson_interval(81, 263);
  EXPECT_NEAR(a.lower, 0.2552885198782742, 1e-12);
  EXPECT_NEAR(a.upper, 0.36620957698280004, 1e-12);
  // No success in n: [0, z² / (n + z²)], z = 1.959963984540054.
  const double z2 = 1.959963984540054 * 1.959963984540054;
  const Interval none = wilson_interval(0, 10);
  EXPECT_EQ(none.lower, 0.0);
  EXPECT_NEAR(none.upper, z2 / (10.0 + z2), 1e-13);
  // All successes mirror it.
  const Interval all = wilson_interval(10, 10);
  EXPECT_NEAR(all.lower, 10.0 / (10.0 + z2), 1e-13);
  EXPECT_EQ(all.upper, 1.0);
  // Half of n is centred on 1/2; a higher confidence gives a wider interval.
  const Interval half = wilson_interval(50, 100, 0.99);
  EXPECT_NEAR(half.lower + half.upper, 1.0, 1e-15);
  EXPECT_LT(half.lower, wilson_interval(50, 100).lower);
  // Nothing observed: nothing known.
  EXPECT_EQ(wilson_interval(0, 0).lower, 0.0);
  EXPECT_EQ(wilson_interval(0, 0).upper, 1.0);
}

TEST(StatisticsWilson, CoverageIsNearTheConfidence) {
  // Exact coverage: the binomial probability of the counts whose interval holds p.
  for (const std::size_t n : {20u, 50u, 200u}) {
    double sum = 0.0, worst = 1.0;
    for (int i = 1; i < 100; ++i) {
      const double p = i / 100.0;
      double coverage = 0.0;
      for (std::size_t k = 0; k <= n; ++k) {
        const Interval w = wilson_interval(k, n);
        if (w.lower <= p && p <= w.upper) {
          const double kk = static_cast<double>(k), nn = static_cast<double>(n);
          coverage +=
              std::exp(std::lgamma(nn + 1) - std::lgamma(kk + 1) - std::lgamma(nn - kk + 1) +
                       kk * std::log(p) + (nn - kk) * std::log1p(-p));
        }
      }
      sum += coverage;
      worst = std::min(worst, coverage);
    }
    // Wilson's known behaviour: mean coverage at the nominal level, dips to about 0.91.
    EXPECT_NEAR(sum / 99.0, 0.95, 0.01) << "n = " << n;
    EXPECT_GT(worst, 0.88) << "n = " << n;
  }
}

TEST(StatisticsWilson, RefusesBadArguments) {
  EXPECT_THAT(test::message_of([] { wilson_interval(1, 2, 1.0); }), HasSubstr("(0, 1)"));
  EXPECT_THAT(test::message_of([] { wilson_interval(1, 2, 0.0); }), HasSubstr("confidence"));
  EXPECT_THAT(test::message_of([] { wilson_interval(3, 2); }), HasSubstr("cannot exceed"));
  EXPECT_THROW(wilson_interval(1, 2, std::nan("")), InvalidArgument);
}

TEST(StatisticsQuantile, InterpolatesBetweenOrderStatistics) {
  // Sorted: 1 1 2 3 4 5 6 9 (n = 8, h = 7 p). By hand:
  // p = 0.25: h = 1.75 → 1 + 0.75 (2 - 1) = 1.75; p = 0.5: h = 3.5 → 3.5;
  // p = 0.9: h = 6.3 → 6 + 0.3 (9 - 6) = 6.9; p = 0.1: h = 0.7 → 1 (a tie).
  const std::vector<double> x = {3, 1, 4, 1, 5, 9, 2, 6};
  EXPECT_DOUBLE_EQ(sample_quantile(x, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(sample_quantile(x, 0.5), 3.5);
  EXPECT_DOUBLE_EQ(sample_quantile(x, 0.9), 6.9);
  EXPECT_EQ(sample_quantile(x, 0.1), 1.0);
  EXPECT_EQ(sample_quantile(x, 0.0), 1.0);
  EXPECT_EQ(sample_quantile(x, 1.0), 9.0);
  EXPECT_EQ(sample_quantile({42.0}, 0.3), 42.0);
  const std::vector<double> q = sample_quantiles(x, {0.9, 0.0, 0.25, 1.0});
  ASSERT_EQ(q.size(), 4u);
  EXPECT_DOUBLE_EQ(q[0], 6.9);
  EXPECT_EQ(q[1], 1.0);
  EXPECT_DOUBLE_EQ(q[2], 1.75);
  EXPECT_EQ(q[3], 9.0);
  // An exact order statistic next to an infinite one is returned as is.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(sample_quantile({1.0, 2.0, inf}, 0.5), 2.0);
  EXPECT_EQ(sample_quantile({1.0, 2.0, inf}, 1.0), inf);
}

TEST(StatisticsQuantile, RefusesBadArguments) {
  EXPECT_THAT(test::message_of([] { sample_quantile({}, 0.5); }), HasSubstr("no values"));
  EXPECT_THAT(test::message_of([] { sample_quantile({1.0}, 1.5); }), HasSubstr("[0, 1]"));
  EXPECT_THAT(test::message_of([] { sample_quantile({1.0}, std::nan("")); }), HasSubstr("[0, 1]"));
  EXPECT_THAT(test::message_of([] {
                sample_quantile({1.0, std::nan("")}, 0.5);
              }),
              HasSubstr("value 1 is NaN"));
  EXPECT_THAT(test::message_of([] {
                sample_quantiles({1.0}, {0.5, -0.1});
              }),
              HasSubstr("p = -0.1"));
}

TEST(StatisticsRanks, TiesShareTheirAverageRank) {
  // Sorted 10 10 20 20 20 30: ranks (1+2)/2, (3+4+5)/3, 6.
  EXPECT_THAT(ranks({10, 20, 10, 30, 20, 20}), ElementsAre(1.5, 4.0, 1.5, 6.0, 4.0, 4.0));
  EXPECT_THAT(ranks({3, 1, 2}), ElementsAre(3.0, 1.0, 2.0));
  EXPECT_TRUE(ranks({}).empty());
}

TEST(StatisticsSpearman, MatchesAHandExampleWithTies) {
  // x ranks 1..5, y = {2, 1, 4, 4, 5} ranks {2, 1, 3.5, 3.5, 5}. Deviations from 3:
  // dx = -2 -1 0 1 2, dy = -1 -2 .5 .5 2; Σdxdy = 8.5, Σdx² = 10, Σdy² = 9.5 → 8.5/√95.
  EXPECT_NEAR(spearman({1, 2, 3, 4, 5}, {2, 1, 4, 4, 5}).value(), 8.5 / std::sqrt(95.0), 1e-15);
  // Monotone maps.
  std::vector<double> x, up, down;
  for (int i = 0; i < 50; ++i) {
    x.push_back(std::sin(i * 1.7) * 10.0);
    up.push_back(std::exp(x.back() / 3.0));
    down.push_back(-x.back() * x.back() * x.back());
  }
  EXPECT_DOUBLE_EQ(spearman(x, up).value(), 1.0);
  EXPECT_DOUBLE_EQ(spearman(x, down).value(), -1.0);
  // A constant side has no correlation: undefined, not 0.
  EXPECT_FALSE(spearman(x, std::vector<double>(50, 2.0)).has_value());
  EXPECT_FALSE(spearman(std::vector<double>(50, 2.0), x).has_value());
  // Symmetric in its arguments.
  EXPECT_DOUBLE_EQ(spearman({2, 1, 4, 4, 5}, {1, 2, 3, 4, 5}).value(), 8.5 / std::sqrt(95.0));
}

TEST(StatisticsSpearman, RefusesBadArguments) {
  EXPECT_THAT(test::message_of([] {
                spearman({1, 2}, {1, 2, 3});
              }),
              HasSubstr("x has 2 values but y has 3"));
  EXPECT_THAT(test::message_of([] { spearman({1}, {1}); }), HasSubstr("1 pair; give at least 2"));
  EXPECT_THAT(test::message_of([] { spearman({1, std::nan("")}, {1, 2}); }), HasSubstr("NaN"));
}

TEST(StatisticsSpearman, PValuesMatchSciPy) {
  std::ifstream in(std::string(SMC_TEST_DATA_DIR) + "/spearman_scipy.json");
  ASSERT_TRUE(in) << "cannot open spearman_scipy.json in " << SMC_TEST_DATA_DIR;
  const nlohmann::json data = nlohmann::json::parse(in);
  ASSERT_GE(data.at("spearman").size(), 10u);
  for (const nlohmann::json& c : data.at("spearman")) {
    const std::vector<double> x = c.at("x"), y = c.at("y");
    const std::optional<RankCorrelation> r = spearman_test(x, y);
    ASSERT_TRUE(r.has_value()) << c.at("name");
    EXPECT_EQ(r->n, x.size());
    EXPECT_NEAR(r->rho, c.at("rho").get<double>(), 1e-14) << c.at("name");
    // p = I_{1−ρ²}((n−2)/2, 1/2) inherits the rounding of 1 − ρ² times (n − 2)/2 in its
    // exponent: 1e-9 relative far in the tail (p ~ 1e-228), 1e-12 elsewhere. SciPy's 0 is an
    // underflow.
    const double p = c.at("p");
    EXPECT_LE(std::abs(r->p_value - p), (p < 1e-100 ? 1e-9 : 1e-12) * p + 1e-300)
        << c.at("name") << ": " << r->p_value << " against SciPy's " << p;
    // The interval holds ρ, within [-1, 1].
    EXPECT_LE(r->interval.lower, r->rho);
    EXPECT_GE(r->interval.upper, r->rho);
    EXPECT_GE(r->interval.lower, -1.0);
    EXPECT_LE(r->interval.upper, 1.0);
  }
}

TEST(StatisticsSpearman, TheFisherIntervalIsAtanhPlusMinusZTimesTheCorrectedError) {
  // n = 28: se = √(1.06 / 25); z = 1.959963984540054.
  std::vector<double> x, y;
  for (int i = 0; i < 28; ++i) {
    x.push_back(i);
    y.push_back(i + 9.0 * std::sin(1.3 * i));
  }
  const RankCorrelation r = spearman_test(x, y).value();
  const double half = 1.959963984540054 * std::sqrt(1.06 / 25.0);
  EXPECT_NEAR(std::atanh(r.interval.lower), std::atanh(r.rho) - half, 1e-12);
  EXPECT_NEAR(std::atanh(r.interval.upper), std::atanh(r.rho) + half, 1e-12);
  // A 99% interval is wider.
  const RankCorrelation wide = spearman_test(x, y, 0.99).value();
  EXPECT_LT(wide.interval.lower, r.interval.lower);
  EXPECT_GT(wide.interval.upper, r.interval.upper);
}

TEST(StatisticsSpearman, ThePValueIsUniformAndTheIntervalCoversUnderIndependence) {
  // 2000 independent pairs of samples of 40: P(p < 0.05) = 5% (binomial sd 0.5%), and the
  // 95% interval holds the true ρ = 0 in 95% of them.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  int small = 0, covered = 0;
  const int trials = 2000;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> x(40), y(40);
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = normal(rng);
      y[i] = normal(rng);
    }
    const RankCorrelation r = spearman_test(x, y).value();
    small += r.p_value < 0.05 ? 1 : 0;
    covered += r.interval.lower <= 0.0 && 0.0 <= r.interval.upper ? 1 : 0;
  }
  EXPECT_NEAR(small / double(trials), 0.05, 0.02);
  EXPECT_NEAR(covered / double(trials), 0.95, 0.02);
}

TEST(StatisticsSpearman, UndefinedCasesAreEmptyAndTheEndsAreExact) {
  // Fewer than 3 pairs, or a constant side: no test.
  EXPECT_FALSE(spearman_test({1, 2}, {2, 1}).has_value());
  EXPECT_FALSE(spearman_test({}, {}).has_value());
  EXPECT_FALSE(spearman_test({1, 2, 3, 4}, {5, 5, 5, 5}).has_value());
  EXPECT_FALSE(spearman_test({7, 7, 7}, {1, 2, 3}).has_value());
  // A perfect relation: p = 0 and the interval is the point.
  const RankCorrelation perfect = spearman_test({1, 2, 3, 4, 5}, {10, 20, 30, 40, 50}).value();
  EXPECT_EQ(perfect.rho, 1.0);
  EXPECT_EQ(perfect.p_value, 0.0);
  EXPECT_EQ(perfect.interval.lower, 1.0);
  // n = 3: one degree of freedom (Cauchy: p = 1 − (2/π) atan |t|), and nothing known of the
  // interval. ρ = 0.5: t = 0.5 √(1 / 0.75).
  const RankCorrelation three = spearman_test({1, 2, 3}, {1, 3, 2}).value();
  EXPECT_DOUBLE_EQ(three.rho, 0.5);
  EXPECT_NEAR(three.p_value, 1.0 - 2.0 / std::numbers::pi * std::atan(0.5 / std::sqrt(0.75)),
              1e-14);
  EXPECT_EQ(three.interval.lower, -1.0);
  EXPECT_EQ(three.interval.upper, 1.0);
  EXPECT_THAT(test::message_of([] {
                spearman_test({1, 2}, {1, 2, 3});
              }),
              HasSubstr("x has 2 values but y has 3"));
  EXPECT_THAT(test::message_of([] {
                spearman_test({1, 2, 3}, {1, 2, 3}, 1.0);
              }),
              HasSubstr("confidence"));
  EXPECT_THROW(spearman_test({1, 2, std::nan("")}, {1, 2, 3}), InvalidArgument);
}

TEST(StatisticsBonferroni, MultipliesByTheTests) {
  EXPECT_TRUE(bonferroni_significant(0.009, 5));   // 0.045 < 0.05
  EXPECT_FALSE(bonferroni_significant(0.011, 5));  // 0.055
  EXPECT_TRUE(bonferroni_significant(0.011, 1));
  EXPECT_FALSE(bonferroni_significant(0.01, 5));  // 0.05 is not below 0.05
  EXPECT_FALSE(bonferroni_significant(0.0, 0));   // no test, nothing significant
  EXPECT_TRUE(bonferroni_significant(0.004, 2, 0.01));
}

}  // namespace statistics_test
}  // namespace
}  // namespace smc::study
