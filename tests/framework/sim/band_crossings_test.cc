// The sign-switch count (band_crossings): crossings of a band around zero, with hysteresis,
// against counts known in closed form.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/metrics.h>
#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <random>

namespace band_crossings_test {

Eigen::RowVectorXd row(std::initializer_list<double> values) {
  Eigen::RowVectorXd r(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double v : values) r(i++) = v;
  return r;
}

// A sin(2π t / period) sampled every dt over `periods` periods, from a phase of a quarter
// sample (no sample on a zero).
Eigen::RowVectorXd sine(double amplitude, int periods, int per_period) {
  const Eigen::Index n = static_cast<Eigen::Index>(periods) * per_period;
  Eigen::RowVectorXd r(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    r(k) = amplitude * std::sin(2.0 * std::numbers::pi * (static_cast<double>(k) + 0.25) /
                                static_cast<double>(per_period));
  }
  return r;
}

TEST(BandCrossings, ASineThroughTheBandSwitchesTwicePerPeriodLessTheFirstExcursion) {
  // 7 periods: 14 excursions out of the band, alternating in sign; the first sets the side.
  const Eigen::RowVectorXd s = sine(2.0, 7, 100);
  EXPECT_EQ(smc::band_crossings(s, 0.0), 13);
  EXPECT_EQ(smc::band_crossings(s, 1.0), 13);
  EXPECT_EQ(smc::band_crossings(s, 1.99), 13);
  // A band wider than the amplitude is never left.
  EXPECT_EQ(smc::band_crossings(s, 2.0), 0);
}

TEST(BandCrossings, ExcursionsInsideTheBandCountNothing) {
  // Dithering about zero inside ±1 between two excursions: one switch (2 → −2) and back.
  EXPECT_EQ(smc::band_crossings(row({2.0, 0.5, -0.5, 0.5, -0.9, -2.0, 0.9, -0.3, 2.0}), 1.0), 2);
  // Touching the band is not leaving it (strictly beyond ±b).
  EXPECT_EQ(smc::band_crossings(row({1.0, -1.0, 1.0, -1.0}), 1.0), 0);
  // Back to the same side after a visit inside the band: no switch.
  EXPECT_EQ(smc::band_crossings(row({3.0, 0.0, 0.0, 3.0, -0.5, 3.0}), 1.0), 0);
  EXPECT_EQ(smc::band_crossings(Eigen::RowVectorXd(), 1.0), 0);
}

TEST(BandCrossings, RoundingNoiseAboutZeroCountsOnlyWithoutABand) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-1e-14, 1e-14);
  Eigen::RowVectorXd s(5000);
  for (Eigen::Index k = 0; k < s.size(); ++k) s(k) = noise(rng);
  // Band 0: every change of sign, zeros skipped, counted here directly.
  long long changes = 0;
  double previous = 0.0;
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    if (s(k) == 0.0) continue;
    if (previous != 0.0 && std::signbit(previous) != std::signbit(s(k))) ++changes;
    previous = s(k);
  }
  EXPECT_GT(changes, 1000);
  EXPECT_EQ(smc::band_crossings(s, 0.0), changes);
  EXPECT_EQ(smc::band_crossings(s, 1e-12), 0);
}

TEST(BandCrossings, TheRelativeBandIsValidatedByName) {
  smc::MetricOptions o;
  for (double bad : {-1e-9, 1.0, 2.0, std::nan("")}) {
    o.switch_band = bad;
    try {
      smc::validate(o);
      ADD_FAILURE() << "accepted switch_band = " << bad;
    } catch (const smc::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("metrics.switch_band: must lie in [0, 1)"),
                std::string::npos)
          << e.what();
    }
  }
  o.switch_band = 0.0;
  EXPECT_NO_THROW(smc::validate(o));
}

}  // namespace band_crossings_test
