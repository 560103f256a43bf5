// Sampling of uncertain parameters: the normal quantile against high-precision values, the
// moments of each marginal against their formulas, draws that depend only on (seed, index),
// Latin hypercube strata, the Gaussian copula's correlation, and every refusal.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/study/sampling.h>
#include <smc/study/statistics.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <thread>
#include <vector>

#include "support/expect.h"

namespace smc::study {
namespace {
namespace sampling_test {

using ::testing::HasSubstr;

// Independent of the code under test: Φ and φ from the standard library.
double phi_cdf(double z) {
  return 0.5 * std::erfc(-z / std::numbers::sqrt2);
}
double phi_pdf(double z) {
  return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi);
}

Distribution uniform(double lo, double hi) {
  return {DistributionKind::kUniform, lo, hi, 0, 1};
}
Distribution normal(double mean, double sd) {
  return {DistributionKind::kNormal, 0, 1, mean, sd};
}
Distribution truncated(double mean, double sd, double lo, double hi) {
  return {DistributionKind::kTruncatedNormal, lo, hi, mean, sd};
}
Distribution log_uniform(double lo, double hi) {
  return {DistributionKind::kLogUniform, lo, hi, 0, 1};
}

// The CDF of each marginal, written from its definition.
double cdf(const Distribution& d, double x) {
  switch (d.kind) {
    case DistributionKind::kUniform:
      return (x - d.min) / (d.max - d.min);
    case DistributionKind::kNormal:
      return phi_cdf((x - d.mean) / d.std);
    case DistributionKind::kTruncatedNormal: {
      const double a = (d.min - d.mean) / d.std, b = (d.max - d.mean) / d.std;
      const double z = (x - d.mean) / d.std;
      if (a > 0.0) return (phi_cdf(-a) - phi_cdf(-z)) / (phi_cdf(-a) - phi_cdf(-b));  // no 1 - Φ
      return (phi_cdf(z) - phi_cdf(a)) / (phi_cdf(b) - phi_cdf(a));
    }
    case DistributionKind::kLogUniform:
      return std::log(x / d.min) / std::log(d.max / d.min);
  }
  return 0.0;
}

SamplingPlan plan_of(std::vector<Distribution> parameters, std::size_t samples,
                     std::uint64_t seed = 7) {
  SamplingPlan p;
  p.parameters = std::move(parameters);
  p.samples = samples;
  p.seed = seed;
  return p;
}

std::vector<std::vector<double>> draw_all(const Sampler& s) {
  std::vector<std::vector<double>> out(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) s.draw(i, out[i]);
  return out;
}

TEST(SamplingNormal, QuantileMatchesHighPrecisionValues) {
  // Φ⁻¹ of the double nearest p, from mpmath at 60 digits (findroot on log ncdf(x) = log p).
  const std::vector<std::pair<double, double>> known = {
      {1e-300, -37.047096299361199237},  {1e-100, -21.273453560965324294},
      {1e-20, -9.2623400897984075796},   {1e-10, -6.3613409024040561991},
      {0.001, -3.0902323061678135354},   {0.025, -1.9599639845400542118},
      {0.3, -0.52440051270804081597},    {0.975, 1.9599639845400538556},
      {1 - 1e-10, 6.3613408896974218642}};
  for (const auto& [p, x] : known) {
    EXPECT_NEAR(normal_inverse_cdf(p), x, 2e-15 * std::abs(x)) << "p = " << p;
  }
  EXPECT_EQ(normal_inverse_cdf(0.5), 0.0);
  EXPECT_EQ(normal_inverse_cdf(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(normal_inverse_cdf(1.0), std::numeric_limits<double>::infinity());
}

TEST(SamplingNormal, QuantileInvertsTheCdfIntoTheTails) {
  for (double e = -300.0; e <= -0.31; e += 0.37) {  // p from 1e-300 to 0.47
    const double p = std::pow(10.0, e);
    const double x = normal_inverse_cdf(p);
    // Rounding x to a double alone moves Φ(x) by about |x|·ulp(x)·p.
    EXPECT_NEAR(phi_cdf(x), p, p * (1e-14 + 1e-15 * x * x)) << "p = " << p;
    // Upper tail: the complement q = 1 - (1 - p) (exact) is what must be accurate.
    if (1.0 - p < 1.0) {
      const double q = 1.0 - (1.0 - p);
      EXPECT_NEAR(phi_cdf(-normal_inverse_cdf(1.0 - p)), q, q * (1e-14 + 1e-15 * x * x))
          << "1 - " << p;
    }
  }
  for (int k = 1; k < 1000; ++k) {
    const double p = k / 1000.0;
    EXPECT_NEAR(normal_cdf(normal_inverse_cdf(p)), p, 4e-16) << "p = " << p;
  }
  EXPECT_DOUBLE_EQ(normal_cdf(1.959963984540054), 0.975);
}

// Mean and variance of `n` draws of one marginal within 5 standard errors of the formulas,
// each standard error from the sample's own moments.
void expect_moments(const Distribution& d, double mean, double variance, std::size_t n = 100000) {
  const Sampler s(plan_of({d}, n, 11));
  std::vector<double> v, x(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.draw(i, v);
    x[i] = v[0];
  }
  double m = 0.0;
  for (const double xi : x) m += xi;
  m /= static_cast<double>(n);
  double m2 = 0.0, m4 = 0.0;
  for (const double xi : x) {
    const double e2 = (xi - m) * (xi - m);
    m2 += e2;
    m4 += e2 * e2;
  }
  m2 /= static_cast<double>(n);
  m4 /= static_cast<double>(n);
  const double se_mean = std::sqrt(m2 / static_cast<double>(n));
  const double se_var = std::sqrt((m4 - m2 * m2) / static_cast<double>(n));
  EXPECT_NEAR(m, mean, 5.0 * se_mean) << to_string(d.kind);
  EXPECT_NEAR(m2, variance, 5.0 * se_var) << to_string(d.kind);
  if (d.kind != DistributionKind::kNormal) {
    for (const double xi : x) {
      ASSERT_GE(xi, d.min);
      ASSERT_LE(xi, d.max);
    }
  }
}

TEST(SamplingMarginals, MomentsMatchTheFormulas) {
  expect_moments(uniform(-2.0, 5.0), 1.5, 49.0 / 12.0);
  expect_moments(normal(3.0, 0.5), 3.0, 0.25);
  // log_uniform on [a, b]: E X = (b - a) / ln(b/a), E X² = (b² - a²) / (2 ln(b/a)).
  const double a = 0.01, b = 100.0, l = std::log(b / a);
  const double ex = (b - a) / l;
  expect_moments(log_uniform(a, b), ex, (b * b - a * a) / (2.0 * l) - ex * ex);
  // truncated normal: with α, β the standardized bounds and Z = Φ(β) - Φ(α),
  // mean μ + σ (φ(α) - φ(β)) / Z, variance σ² [1 + (α φ(α) - β φ(β)) / Z - ((φ(α) - φ(β)) / Z)²].
  const auto tn = [](double mu, double sd, double lo, double hi) {
    const double al = (lo - mu) / sd, be = (hi - mu) / sd;
    // The mass from the tail side (1 - Φ would cancel in the right tail).
    const double z = al > 0.0 ? phi_cdf(-al) - phi_cdf(-be) : phi_cdf(be) - phi_cdf(al);
    const double r = (phi_pdf(al) - phi_pdf(be)) / z;
    expect_moments(truncated(mu, sd, lo, hi), mu + sd * r,
                   sd * sd * (1.0 + (al * phi_pdf(al) - be * phi_pdf(be)) / z - r * r));
  };
  tn(1.0, 2.0, -1.0, 4.0);   // around the mean
  tn(0.0, 1.0, -9.0, -8.0);  // far in the left tail
  tn(0.0, 1.0, 8.0, 9.0);    // far in the right tail (1 - Φ would cancel)
  tn(0.0, 1.0, 30.0, 31.0);  // mass 5e-198
}

TEST(SamplingMarginals, QuantileIsTheInverseOfTheCdf) {
  const std::vector<Distribution> ds = {uniform(-1.0, 3.0), normal(2.0, 3.0),
                                        truncated(0.0, 1.0, -0.5, 2.0), truncated(0.0, 1.0, 6, 7),
                                        log_uniform(1e-3, 10.0)};
  for (const Distribution& d : ds) {
    for (int k = 1; k < 100; ++k) {
      const double p = k / 100.0;
      EXPECT_NEAR(cdf(d, inverse_cdf(d, p)), p, 1e-12) << to_string(d.kind) << " p = " << p;
    }
  }
  EXPECT_EQ(inverse_cdf(normal(4.0, 0.0), 0.9), 4.0);  // std = 0: a constant
}

TEST(SamplingDeterminism, ADrawDependsOnlyOnSeedAndIndex) {
  const SamplingPlan plan = plan_of({uniform(0, 1), normal(0, 1), truncated(0, 1, 0, 2)}, 500);
  const Sampler forward(plan), backward(plan);
  const auto reference = draw_all(forward);
  std::vector<double> v;
  for (std::size_t i = plan.samples; i-- > 0;) {
    backward.draw(i, v);
    ASSERT_EQ(v, reference[i]) << "sample " << i;  // bit for bit
  }
  // From four threads at once, interleaved.
  std::vector<std::vector<double>> threaded(plan.samples);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < plan.samples; i += 4) forward.draw(i, threaded[i]);
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(threaded, reference);
  // Plain sampling: the sample count changes nothing; the seed changes everything.
  SamplingPlan more = plan;
  more.samples = 20000;
  const Sampler bigger(more);
  for (std::size_t i = 0; i < plan.samples; ++i) {
    bigger.draw(i, v);
    ASSERT_EQ(v, reference[i]) << "sample " << i;
  }
  SamplingPlan other = plan;
  other.seed = 8;
  const auto reseeded = draw_all(Sampler(other));
  for (std::size_t i = 0; i < plan.samples; ++i) {
    for (std::size_t j = 0; j < v.size(); ++j) ASSERT_NE(reseeded[i][j], reference[i][j]);
  }
  // Neither equal across dimensions nor across neighbouring indices.
  for (std::size_t i = 0; i + 1 < plan.samples; ++i) {
    ASSERT_NE(cdf(plan.parameters[0], reference[i][0]), cdf(plan.parameters[1], reference[i][1]));
    ASSERT_NE(reference[i][0], reference[i + 1][0]);
  }
}

TEST(SamplingLatinHypercube, EachStratumOfEachDimensionIsHitOnce) {
  const std::vector<Distribution> ds = {uniform(-1, 1), normal(5, 2), truncated(0, 1, 3, 5),
                                        log_uniform(0.1, 1000)};
  for (const std::size_t n : {1u, 7u, 1000u}) {
    SamplingPlan plan = plan_of(ds, n, 3);
    plan.latin_hypercube = true;
    const auto x = draw_all(Sampler(plan));
    for (std::size_t j = 0; j < ds.size(); ++j) {
      std::vector<int> hits(n, 0);
      for (std::size_t i = 0; i < n; ++i) {
        const double u = cdf(ds[j], x[i][j]);
        ASSERT_GT(u, 0.0);
        ASSERT_LT(u, 1.0);
        ++hits[static_cast<std::size_t>(u * static_cast<double>(n))];
      }
      for (std::size_t k = 0; k < n; ++k) {
        EXPECT_EQ(hits[k], 1) << "n " << n << ", dimension " << j << ", stratum " << k;
      }
    }
    // The dimensions are shuffled independently, not in lockstep.
    if (n == 1000) {
      std::vector<double> a(n), b(n);
      for (std::size_t i = 0; i < n; ++i) a[i] = x[i][0], b[i] = x[i][1];
      EXPECT_LT(std::abs(spearman(a, b).value()), 0.1);
    }
  }
}

// The Pearson correlation of the normal scores Φ⁻¹(F(x)) of the draws.
Eigen::MatrixXd score_correlation(const std::vector<Distribution>& ds,
                                  const std::vector<std::vector<double>>& x) {
  const auto n = static_cast<Eigen::Index>(x.size()), d = static_cast<Eigen::Index>(ds.size());
  Eigen::MatrixXd z(n, d);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < d; ++j) {
      const Distribution& dist = ds[static_cast<std::size_t>(j)];
      const double v = x[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      z(i, j) = dist.kind == DistributionKind::kNormal ? (v - dist.mean) / dist.std
                                                       : normal_inverse_cdf(cdf(dist, v));
    }
  }
  const Eigen::MatrixXd centered = z.rowwise() - z.colwise().mean();
  const Eigen::MatrixXd cov = centered.transpose() * centered / static_cast<double>(n);
  const Eigen::VectorXd sd = cov.diagonal().cwiseSqrt();
  return cov.cwiseQuotient(sd * sd.transpose());
}

TEST(SamplingCorrelation, NormalScoresHaveTheTargetCorrelation) {
  const std::vector<Distribution> ds = {normal(1, 2), uniform(0, 10), log_uniform(1, 100),
                                        truncated(0, 1, -1, 3)};
  Eigen::Matrix4d c;
  c << 1.0, 0.7, -0.3, 0.2,  //
      0.7, 1.0, 0.1, 0.5,    //
      -0.3, 0.1, 1.0, 0.0,   //
      0.2, 0.5, 0.0, 1.0;
  for (const bool lhs : {false, true}) {
    SamplingPlan plan = plan_of(ds, 50000, 5);
    plan.correlation = c;
    plan.latin_hypercube = lhs;
    const auto x = draw_all(Sampler(plan));
    const Eigen::MatrixXd r = score_correlation(ds, x);
    for (Eigen::Index i = 0; i < 4; ++i) {
      for (Eigen::Index j = 0; j < i; ++j) {
        EXPECT_NEAR(r(i, j), c(i, j), 0.02) << "(" << i << ", " << j << ") lhs " << lhs;
      }
    }
    // Rank correlation of a Gaussian copula: (6/π) asin(ρ/2).
    std::vector<double> a(x.size()), b(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) a[i] = x[i][0], b[i] = x[i][1];
    EXPECT_NEAR(spearman(a, b).value(), 6.0 / std::numbers::pi * std::asin(0.35), 0.02);
    // The marginals are unchanged: the uniform's mean and the truncated normal's bounds.
    double mean = 0.0;
    for (const auto& xi : x) {
      mean += xi[1];
      ASSERT_GE(xi[3], -1.0);
      ASSERT_LE(xi[3], 3.0);
    }
    EXPECT_NEAR(mean / static_cast<double>(x.size()), 5.0, 5.0 * 10.0 / std::sqrt(12.0 * 5e4));
  }
}

std::string plan_error(const std::function<void(SamplingPlan&)>& edit) {
  SamplingPlan plan = plan_of({normal(0, 1), uniform(0, 1), uniform(1, 2)}, 10);
  edit(plan);
  return test::message_of([&] {
    const Sampler s(plan);
    (void)s;
  });
}

TEST(SamplingValidate, RefusesEachBadDistributionByField) {
  const auto error = [](const Distribution& d) { return test::message_of([&] { validate(d); }); };
  EXPECT_THAT(error(uniform(2, 1)), HasSubstr("bounds in the wrong order"));
  EXPECT_THAT(error(uniform(1, 1)), HasSubstr("min = 1 must be below max = 1"));
  EXPECT_THAT(error(log_uniform(3, 2)), HasSubstr("wrong order"));
  EXPECT_THAT(error(truncated(0, 1, 3, 2)), HasSubstr("wrong order"));
  EXPECT_THAT(error(uniform(0, std::numeric_limits<double>::infinity())),
              HasSubstr("max = inf is not finite"));
  EXPECT_THAT(error(normal(std::nan(""), 1)), HasSubstr("mean = nan is not finite"));
  EXPECT_THAT(error(normal(0, -1)), HasSubstr("std = -1 must be >= 0"));
  EXPECT_EQ(error(normal(0, 0)), "(no exception)");
  EXPECT_THAT(error(truncated(0, 0, -1, 1)), HasSubstr("std = 0 must be > 0"));
  EXPECT_THAT(error(log_uniform(0, 1)), HasSubstr("min = 0 must be > 0"));
  EXPECT_THAT(error(log_uniform(-1, 1)), HasSubstr("must be > 0"));
  EXPECT_THAT(error(truncated(0, 1, 40, 41)), HasSubstr("no sample can be drawn reliably"));
  EXPECT_THAT(error(truncated(0, 1, -41, -40)), HasSubstr("no sample can be drawn reliably"));
  EXPECT_EQ(error(truncated(0, 1, 30, 31)), "(no exception)");
  EXPECT_THAT(error({static_cast<DistributionKind>(9), 0, 1, 0, 1}),
              HasSubstr("unknown distribution kind"));
  EXPECT_THAT(test::message_of([] { inverse_cdf(uniform(0, 1), 1.0); }),
              HasSubstr("must lie in (0, 1)"));
  EXPECT_THAT(test::message_of([] { inverse_cdf(uniform(1, 0), 0.5); }), HasSubstr("wrong order"));
  EXPECT_THAT(test::message_of([] { normal_inverse_cdf(1.5); }), HasSubstr("give p in [0, 1]"));
  EXPECT_THAT(test::message_of([] { normal_inverse_cdf(std::nan("")); }),
              HasSubstr("not a probability"));
  EXPECT_THROW(validate(uniform(2, 1)), InvalidArgument);
}

TEST(SamplingValidate, RefusesEachBadPlan) {
  EXPECT_EQ(plan_error([](SamplingPlan&) {}), "(no exception)");
  EXPECT_THAT(plan_error([](SamplingPlan& p) { p.samples = 0; }), HasSubstr("samples = 0"));
  EXPECT_THAT(plan_error([](SamplingPlan& p) { p.parameters[2].min = 5; }),
              HasSubstr("parameter 2: uniform: min = 5 must be below max = 2"));
  EXPECT_THAT(plan_error([](SamplingPlan& p) { p.correlation = Eigen::Matrix2d::Identity(); }),
              HasSubstr("correlation is 2x2 but there are 3 parameters"));
  const auto with = [](double c01, double c10, double c12, double d1) {
    return plan_error([=](SamplingPlan& p) {
      Eigen::Matrix3d c;
      c << 1, c01, 0, c10, d1, c12, 0, c12, 1;
      p.correlation = c;
    });
  };
  EXPECT_EQ(with(0.5, 0.5, 0.3, 1.0), "(no exception)");
  EXPECT_THAT(with(0.5, 0.4, 0.0, 1.0), HasSubstr("must be symmetric"));
  EXPECT_THAT(with(0.5, 0.5, 0.0, 0.9), HasSubstr("correlation[1][1] = 0.9"));
  EXPECT_THAT(with(1.5, 1.5, 0.0, 1.0), HasSubstr("must lie in [-1, 1]"));
  EXPECT_THAT(with(std::nan(""), 0.5, 0.0, 1.0), HasSubstr("correlation[0][1] = nan"));
  EXPECT_THAT(with(0.9, 0.9, -0.9, 1.0), HasSubstr("not positive definite"));
  EXPECT_THAT(with(1.0, 1.0, 0.0, 1.0), HasSubstr("not positive definite"));
  EXPECT_THAT(plan_error([](SamplingPlan& p) {
                p.latin_hypercube = true;
                p.samples = (std::size_t{1} << 32) + 1;
                p.parameters.clear();
              }),
              HasSubstr("exceeds 2^32"));
  const Sampler s(plan_of({normal(0, 1)}, 3));
  std::vector<double> v;
  EXPECT_THAT(test::message_of([&] { s.draw(3, v); }), HasSubstr("the plan has 3 samples"));
}

TEST(SamplingNames, KindsHaveTheirConfigurationNames) {
  EXPECT_STREQ(to_string(DistributionKind::kUniform), "uniform");
  EXPECT_STREQ(to_string(DistributionKind::kNormal), "normal");
  EXPECT_STREQ(to_string(DistributionKind::kTruncatedNormal), "truncated_normal");
  EXPECT_STREQ(to_string(DistributionKind::kLogUniform), "log_uniform");
}

}  // namespace sampling_test
}  // namespace
}  // namespace smc::study
