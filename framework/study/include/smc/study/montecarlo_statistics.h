#pragma once
/// @file montecarlo_statistics.h
/// What a Monte Carlo run's samples say: the share of each verdict with its Wilson interval,
/// the quantiles of each metric, the rank correlation of every key with every metric (and the
/// driver among them, Bonferroni-corrected), and the worst samples. Every figure carries the
/// sample count it rests on.

#include <smc/study/montecarlo.h>
#include <smc/study/statistics.h>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace smc::study {

/// What the samples say. Every figure carries the sample count it rests on.
struct MonteCarloStatistics {
  std::size_t samples = 0;  ///< Flown.
  std::size_t planned = 0;
  /// One verdict's share of the flown samples. Verdicts that coincide by definition are one
  /// row: a run settles only once it has completed, so the requirement "settled" is the
  /// stable row; with no bound required, "passed" is the stable row too.
  struct Fraction {
    std::string what;  ///< "completed", "stable (completed and settled)", a bound's text, "passed".
    /// The other verdicts this row is by definition ("settled (required)", "passed (every
    /// requirement)"); empty when none.
    std::vector<std::string> same_as;
    std::size_t count = 0;
    std::size_t n = 0;  ///< The samples it rests on (every flown sample).
    double fraction = 0.0;
    Interval ci;  ///< 95% Wilson interval.
  };
  std::vector<Fraction> fractions;
  /// The rank correlation of each key with a metric is significant when its two-sided p-value
  /// times the number of sampled keys (Bonferroni) is below this.
  static constexpr double kAlpha = 0.05;
  struct Quantiles {
    std::string metric;
    std::size_t defined = 0;     ///< Completed samples where it has a finite value: the n.
    std::vector<double> values;  ///< At statistics_quantiles(); empty when defined == 0.
    /// The key with the smallest p-value, when it is significant at kAlpha after the
    /// Bonferroni correction over the keys; empty when no key is (or none is defined).
    std::string driver;
    std::optional<RankCorrelation> driver_test;  ///< The driver's correlation.
    /// Some key has a defined correlation with the metric (so an empty driver means "no key
    /// is significant", not "undefined").
    bool tested = false;
  };
  std::vector<Quantiles> quantiles;
  /// Spearman rank correlation of each key (rows) with each metric (columns), over the
  /// completed samples where the metric is defined, with its p-value and 95% interval; empty
  /// (undefined) with fewer than 3 such samples or when the key or the metric is constant.
  std::vector<std::vector<std::optional<RankCorrelation>>> correlation;
  std::vector<std::size_t> worst;  ///< Indices into the records, worst first.
  std::size_t failed = 0;          ///< Samples that could not be flown (outcome "failed").
  /// Why the first failed sample failed (flown again for its message); empty when none did.
  std::string first_failure;
};

/// The quantile levels of the report: 0, 5, 25, 50, 75, 95 and 100%.
const std::vector<double>& statistics_quantiles();

/// The statistics of `records` (flown by run_samples() of `spec`). The first failed sample is
/// flown again for its reason, which the records do not keep.
MonteCarloStatistics montecarlo_statistics(const MonteCarloSpec& spec,
                                           const std::vector<SampleRecord>& records);

}  // namespace smc::study
