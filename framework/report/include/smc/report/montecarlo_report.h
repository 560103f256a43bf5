#pragma once
/// @file montecarlo_report.h
/// The statistics of a Monte Carlo run's samples (fractions with Wilson intervals, quantiles,
/// rank correlations, the worst samples), report.md and montecarlo.json.

#include <smc/compose/montecarlo_run.h>
#include <smc/study/statistics.h>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace smc::report {

/// What the samples say. Every figure carries the sample count it rests on.
struct MonteCarloReport {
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
    study::Interval ci;  ///< 95% Wilson interval.
  };
  std::vector<Fraction> fractions;
  /// The rank correlation of each key with a metric is significant when its two-sided p-value
  /// times the number of sampled keys (Bonferroni) is below this.
  static constexpr double kAlpha = 0.05;
  struct Quantiles {
    std::string metric;
    std::size_t defined = 0;     ///< Completed samples where it has a finite value: the n.
    std::vector<double> values;  ///< At report_quantiles(); empty when defined == 0.
    /// The key with the smallest p-value, when it is significant at kAlpha after the
    /// Bonferroni correction over the keys; empty when no key is (or none is defined).
    std::string driver;
    std::optional<study::RankCorrelation> driver_test;  ///< The driver's correlation.
    /// Some key has a defined correlation with the metric (so an empty driver means "no key
    /// is significant", not "undefined").
    bool tested = false;
  };
  std::vector<Quantiles> quantiles;
  /// Spearman rank correlation of each key (rows) with each metric (columns), over the
  /// completed samples where the metric is defined, with its p-value and 95% interval; empty
  /// (undefined) with fewer than 3 such samples or when the key or the metric is constant.
  std::vector<std::vector<std::optional<study::RankCorrelation>>> correlation;
  std::vector<std::size_t> worst;  ///< Indices into the records, worst first.
  std::size_t failed = 0;          ///< Samples that could not be flown (outcome "failed").
  /// Why the first failed sample failed (flown again for its message); empty when none did.
  std::string first_failure;
};

/// The quantile levels of the report: 0, 5, 25, 50, 75, 95 and 100%.
const std::vector<double>& report_quantiles();

/// The statistics of `records`.
MonteCarloReport montecarlo_report(const compose::MonteCarloJob& job,
                                   const std::vector<compose::SampleRecord>& records);
/// report.md.
std::string montecarlo_markdown(const compose::MonteCarloJob& job,
                                const std::vector<compose::SampleRecord>& records,
                                const MonteCarloReport& report);
/// montecarlo.json: the plan, the fractions, quantiles, correlations and worst samples.
nlohmann::json montecarlo_json(const compose::MonteCarloJob& job,
                               const std::vector<compose::SampleRecord>& records,
                               const MonteCarloReport& report);

}  // namespace smc::report
