// The chatter metric's spectrum (high_frequency_fraction) against closed forms and against a
// direct discrete Fourier transform in long double.

#include <gtest/gtest.h>

#include <smc/core/metrics.h>
#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <random>

namespace chatter_spectrum_test {

constexpr double kPi = std::numbers::pi;

// The same share from the definition: the one-sided periodogram of x − mean(x), zero-padded
// to the next power of two, summed directly bin by bin in long double.
double direct_fraction(const Eigen::VectorXd& x, double Ts, double cutoff_hz) {
  std::size_t N = 1;
  while (N < static_cast<std::size_t>(x.size())) N *= 2;
  const long double mean = x.mean();
  long double total = 0.0L, high = 0.0L;
  for (std::size_t k = 1; k <= N / 2; ++k) {
    long double re = 0.0L, im = 0.0L;
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      const long double a = -2.0L * std::numbers::pi_v<long double> * static_cast<long double>(k) *
                            static_cast<long double>(j) / static_cast<long double>(N);
      re += (x(j) - mean) * std::cos(a);
      im += (x(j) - mean) * std::sin(a);
    }
    const long double p = (k == N / 2 ? 1.0L : 2.0L) * (re * re + im * im);
    total += p;
    if (static_cast<double>(k) / (static_cast<double>(N) * Ts) > cutoff_hz) high += p;
  }
  return total > 0.0L ? static_cast<double>(high / total) : 0.0;
}

// cos(2π k0 j / N): all its power is in bin k0, at k0 / (N Ts) Hz.
Eigen::VectorXd cosine_on_bin(Eigen::Index N, double k0, double amplitude) {
  Eigen::VectorXd x(N);
  for (Eigen::Index j = 0; j < N; ++j) {
    x(j) = amplitude * std::cos(2.0 * kPi * k0 * static_cast<double>(j) / static_cast<double>(N));
  }
  return x;
}

TEST(ChatterSpectrum, ACosineOnABinIsAllAboveOrAllBelowTheCutoff) {
  const double Ts = 1e-3;
  const Eigen::Index N = 1024;                             // No padding: bin k is at k / 1.024 Hz.
  const Eigen::VectorXd x = cosine_on_bin(N, 100.0, 3.0);  // 97.66 Hz.
  EXPECT_NEAR(smc::high_frequency_fraction(x, Ts, 50.0), 1.0, 1e-13);
  EXPECT_NEAR(smc::high_frequency_fraction(x, Ts, 150.0), 0.0, 1e-13);
}

TEST(ChatterSpectrum, TwoCosinesSplitTheirPowerByTheSquaresOfTheirAmplitudes) {
  const double Ts = 1e-3;
  const Eigen::Index N = 4096;
  const double a_low = 2.0, a_high = 0.5;
  const Eigen::VectorXd x =
      cosine_on_bin(N, 40.0, a_low) + cosine_on_bin(N, 1500.0, a_high);  // 9.8 Hz and 366 Hz.
  const double expected = a_high * a_high / (a_low * a_low + a_high * a_high);
  for (const double cutoff : {10.0, 100.0, 365.0}) {
    EXPECT_NEAR(smc::high_frequency_fraction(x, Ts, cutoff), expected, 1e-12) << cutoff;
  }
  EXPECT_NEAR(smc::high_frequency_fraction(x, Ts, 5.0), 1.0, 1e-12);
  EXPECT_NEAR(smc::high_frequency_fraction(x, Ts, 400.0), 0.0, 1e-12);
  // The Nyquist bin (weight 1 in the one-sided sum): (−1)^j at N/2.
  Eigen::VectorXd nyquist = cosine_on_bin(N, static_cast<double>(N / 2), 1.0);
  EXPECT_NEAR(smc::high_frequency_fraction(nyquist + cosine_on_bin(N, 40.0, 1.0), Ts, 100.0),
              2.0 / 3.0, 1e-12);  // Powers N² (Nyquist, weight 1) and 2 (N/2)² (bin 40).
}

TEST(ChatterSpectrum, PaddedRandomSignalsMatchTheDirectTransformAtEveryCutoff) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const Eigen::Index n : {2, 3, 17, 1500}) {
    Eigen::VectorXd x(n);
    for (Eigen::Index j = 0; j < n; ++j) x(j) = normal(rng) + 0.01 * static_cast<double>(j);
    const double Ts = 2e-3;
    for (const double cutoff : {0.1, 20.0, 60.0, 130.0, 249.0}) {
      EXPECT_NEAR(smc::high_frequency_fraction(x, Ts, cutoff), direct_fraction(x, Ts, cutoff),
                  1e-12)
          << "n = " << n << ", cutoff " << cutoff;
    }
  }
}

TEST(ChatterSpectrum, AConstantOrSingleSampleHasNoHighFrequencyPower) {
  EXPECT_EQ(smc::high_frequency_fraction(Eigen::VectorXd::Constant(300, 4.5), 1e-3, 10.0), 0.0);
  EXPECT_EQ(smc::high_frequency_fraction(Eigen::VectorXd::Constant(1, 4.5), 1e-3, 10.0), 0.0);
}

}  // namespace chatter_spectrum_test
