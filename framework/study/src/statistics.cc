#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/study/sampling.h>
#include <smc/study/special_functions.h>
#include <smc/study/statistics.h>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace smc::study {

namespace {

void require_no_nan(const std::vector<double>& values, const char* who) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::isnan(values[i])) {
      throw InvalidArgument(std::string(who) + ": value " + std::to_string(i) +
                            " is NaN; drop it or replace it first");
    }
  }
}

void require_probability(double p) {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw InvalidArgument("sample_quantile: p = " + format_number(p) + " must lie in [0, 1]");
  }
}

// Type-7 quantile of sorted, non-empty values.
double sorted_quantile(const std::vector<double>& x, double p) {
  const double h = static_cast<double>(x.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const double frac = h - static_cast<double>(lo);
  if (frac == 0.0 || lo + 1 >= x.size()) return x[lo];
  return x[lo] + frac * (x[lo + 1] - x[lo]);
}

void sort_checked(std::vector<double>& values) {
  if (values.empty()) throw InvalidArgument("sample_quantile: no values; give at least one");
  require_no_nan(values, "sample_quantile");
  std::sort(values.begin(), values.end());
}

}  // namespace

Interval wilson_interval(std::size_t successes, std::size_t trials, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw InvalidArgument("wilson_interval: confidence = " + format_number(confidence) +
                          " must lie in (0, 1), e.g. 0.95");
  }
  if (successes > trials) {
    throw InvalidArgument("wilson_interval: " + std::to_string(successes) + " successes of " +
                          std::to_string(trials) + " trials; successes cannot exceed trials");
  }
  if (trials == 0) return {0.0, 1.0};
  const double z = -normal_inverse_cdf(0.5 * (1.0 - confidence));
  const auto n = static_cast<double>(trials);
  const double phat = static_cast<double>(successes) / n;
  const double z2n = z * z / n;
  const double center = (phat + 0.5 * z2n) / (1.0 + z2n);
  const double half = z / (1.0 + z2n) * std::sqrt(phat * (1.0 - phat) / n + 0.25 * z * z / (n * n));
  Interval r{std::clamp(center - half, 0.0, 1.0), std::clamp(center + half, 0.0, 1.0)};
  if (successes == 0) r.lower = 0.0;
  if (successes == trials) r.upper = 1.0;
  return r;
}

double sample_quantile(std::vector<double> values, double p) {
  require_probability(p);
  sort_checked(values);
  return sorted_quantile(values, p);
}

std::vector<double> sample_quantiles(std::vector<double> values, const std::vector<double>& p) {
  for (const double pk : p) require_probability(pk);
  sort_checked(values);
  std::vector<double> out;
  out.reserve(p.size());
  for (const double pk : p) out.push_back(sorted_quantile(values, pk));
  return out;
}

std::vector<double> ranks(const std::vector<double>& x) {
  require_no_nan(x, "ranks");
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i + 1;
    while (j < order.size() && x[order[j]] == x[order[i]]) ++j;
    // Positions i..j-1 (ranks i+1..j) share the average rank.
    const double average = 0.5 * static_cast<double>(i + 1 + j);
    for (std::size_t k = i; k < j; ++k) r[order[k]] = average;
    i = j;
  }
  return r;
}

std::optional<double> spearman(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) {
    throw InvalidArgument("spearman: x has " + std::to_string(x.size()) + " values but y has " +
                          std::to_string(y.size()) + "; give paired values");
  }
  if (x.size() < 2) {
    throw InvalidArgument("spearman: " + plural(static_cast<long long>(x.size()), "pair") +
                          "; give at least 2");
  }
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  // Both rank vectors have mean (n + 1) / 2.
  const double mean = 0.5 * static_cast<double>(x.size() + 1);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    const double dx = rx[i] - mean, dy = ry[i] - mean;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  if (sxx == 0.0 || syy == 0.0) return std::nullopt;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

std::optional<RankCorrelation> spearman_test(const std::vector<double>& x,
                                             const std::vector<double>& y, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw InvalidArgument("spearman_test: confidence = " + format_number(confidence) +
                          " must lie in (0, 1), e.g. 0.95");
  }
  if (x.size() != y.size()) {
    throw InvalidArgument("spearman_test: x has " + std::to_string(x.size()) +
                          " values but y has " + std::to_string(y.size()) + "; give paired values");
  }
  require_no_nan(x, "spearman_test");
  require_no_nan(y, "spearman_test");
  if (x.size() < 3) return std::nullopt;
  const std::optional<double> rho = spearman(x, y);
  if (!rho) return std::nullopt;
  RankCorrelation c;
  c.rho = *rho;
  c.n = x.size();
  const double n = static_cast<double>(c.n);
  // 1 − ρ² as (1 − ρ)(1 + ρ): no cancellation near |ρ| = 1.
  const double one_minus = (1.0 - c.rho) * (1.0 + c.rho);
  c.p_value = one_minus <= 0.0
                  ? 0.0
                  : regularized_incomplete_beta(0.5 * (n - 2.0), 0.5, std::min(1.0, one_minus));
  if (c.n <= 3) {
    c.interval = {-1.0, 1.0};
  } else if (one_minus <= 0.0) {
    c.interval = {c.rho, c.rho};
  } else {
    const double z = -normal_inverse_cdf(0.5 * (1.0 - confidence));
    const double half = z * std::sqrt(1.06 / (n - 3.0));
    const double centre = std::atanh(c.rho);
    c.interval = {std::tanh(centre - half), std::tanh(centre + half)};
  }
  return c;
}

bool bonferroni_significant(double p_value, std::size_t tests, double alpha) {
  return tests > 0 && p_value * static_cast<double>(tests) < alpha;
}

}  // namespace smc::study
