#include <smc/study/montecarlo_statistics.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace smc::study {

namespace {

using Fraction = MonteCarloStatistics::Fraction;

Fraction fraction(const std::string& what, std::size_t count, std::size_t n) {
  return {what,
          {},
          count,
          n,
          n == 0 ? 0.0 : static_cast<double>(count) / static_cast<double>(n),
          wilson_interval(count, n)};
}

// The ranking metric of a sample for "worst": a sample that did not fly or complete is worse
// than any that did; among those, the larger value is worse.
double badness(const SampleRecord& s, std::size_t metric) {
  if (s.outcome != "completed") return std::numeric_limits<double>::infinity();
  const std::optional<double>& v = s.metrics[metric];
  return v ? *v : -std::numeric_limits<double>::infinity();
}

}  // namespace

const std::vector<double>& statistics_quantiles() {
  static const std::vector<double> p = {0.0, 0.05, 0.25, 0.5, 0.75, 0.95, 1.0};
  return p;
}

MonteCarloStatistics montecarlo_statistics(const MonteCarloSpec& spec,
                                           const std::vector<SampleRecord>& records) {
  MonteCarloStatistics r;
  const std::vector<std::string> names = requirement_names(spec.requirements);
  r.samples = records.size();
  r.planned = spec.sampler->size();
  const std::size_t n = records.size();
  std::size_t completed = 0, stable = 0, passed = 0;
  std::vector<std::size_t> met(names.size(), 0);
  for (const SampleRecord& s : records) {
    completed += s.outcome == "completed" ? 1 : 0;
    stable += s.outcome == "completed" && s.settled ? 1 : 0;
    passed += s.passed ? 1 : 0;
    for (std::size_t j = 0; j < met.size(); ++j) met[j] += s.met[j] ? 1 : 0;
  }
  // A run settles only once it has completed: the requirement "settled" is the stable row.
  // With no bound required, passing is being stable.
  r.fractions.push_back(fraction("completed", completed, n));
  r.fractions.push_back(fraction("stable (completed and settled)", stable, n));
  bool bounded = false;
  for (std::size_t j = 0; j < met.size(); ++j) {
    if (names[j] == "settled") {
      r.fractions[1].same_as.push_back("settled (required)");
    } else {
      r.fractions.push_back(fraction(names[j], met[j], n));
      bounded = true;
    }
  }
  if (bounded) {
    r.fractions.push_back(fraction("passed (every requirement)", passed, n));
  } else {
    r.fractions[1].same_as.push_back("passed (every requirement)");
  }
  const std::size_t d = spec.flights->keys().size();
  r.correlation.assign(
      d, std::vector<std::optional<RankCorrelation>>(spec.metrics.size(), std::nullopt));
  for (std::size_t m = 0; m < spec.metrics.size(); ++m) {
    MonteCarloStatistics::Quantiles q{spec.metrics[m], 0, {}, {}, std::nullopt, false};
    std::vector<double> values;
    std::vector<std::vector<double>> keys(d);
    for (const SampleRecord& s : records) {
      if (s.outcome != "completed" || !s.metrics[m] || !std::isfinite(*s.metrics[m])) continue;
      values.push_back(*s.metrics[m]);
      for (std::size_t j = 0; j < d; ++j) keys[j].push_back(s.values[j]);
    }
    q.defined = values.size();
    if (!values.empty()) q.values = sample_quantiles(values, statistics_quantiles());
    // The driver: the key with the smallest p-value (the largest |ρ|: every key's n is the
    // metric's), named only when significant after the Bonferroni correction over the d keys.
    for (std::size_t j = 0; j < d; ++j) {
      const std::optional<RankCorrelation> c = spearman_test(keys[j], values);
      r.correlation[j][m] = c;
      if (!c) continue;
      q.tested = true;
      if (bonferroni_significant(c->p_value, d, MonteCarloStatistics::kAlpha) &&
          (!q.driver_test || std::abs(c->rho) > std::abs(q.driver_test->rho))) {
        q.driver = spec.flights->keys()[j];
        q.driver_test = c;
      }
    }
    r.quantiles.push_back(std::move(q));
  }
  // The worst samples by the ranking metric (first among the metrics, or added to them).
  const std::size_t rank = static_cast<std::size_t>(
      std::find(spec.metrics.begin(), spec.metrics.end(), spec.rank_by) - spec.metrics.begin());
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  const std::size_t k = std::min(spec.worst, n);
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(),
                    [&](std::size_t a, std::size_t b) {
                      const double x = badness(records[a], rank), y = badness(records[b], rank);
                      return x != y ? x > y : a < b;
                    });
  r.worst.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k));
  // samples.csv keeps no messages: the first failed sample is flown again for its reason.
  for (const SampleRecord& s : records) {
    if (s.outcome != "failed") continue;
    if (r.failed++ == 0) {
      r.first_failure = "sample " + std::to_string(s.index) + ": " +
                        spec.flights->fly(s.values, s.noise_seed).failure;
    }
  }
  return r;
}

}  // namespace smc::study
