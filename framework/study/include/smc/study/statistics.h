#pragma once
/// @file statistics.h
/// Small statistics for Monte Carlo summaries: binomial confidence intervals, sample quantiles
/// and rank correlation.

#include <cstddef>
#include <optional>
#include <vector>

namespace smc::study {

/// A closed interval [lower, upper].
struct Interval {
  double lower = 0.0;  ///< lower end
  double upper = 0.0;  ///< upper end
};

/// Wilson score interval of a binomial proportion (`successes` of `trials`) at two-sided
/// `confidence`, clipped to [0, 1]: lower is exactly 0 when successes == 0 and upper exactly 1
/// when successes == trials. trials == 0 gives {0, 1} (nothing is known).
/// @throws InvalidArgument when confidence is not in the open interval (0, 1) or
///         successes > trials.
Interval wilson_interval(std::size_t successes, std::size_t trials, double confidence = 0.95);

/// Sample quantile at p by linear interpolation between order statistics (Hyndman and Fan type
/// 7, NumPy's default): with x sorted and h = (n - 1) p, x[⌊h⌋] + (h - ⌊h⌋)(x[⌊h⌋+1] - x[⌊h⌋]).
/// Sorts a copy. Infinite values are allowed (an exact order statistic is returned as is).
/// @throws InvalidArgument when values is empty or holds a NaN, or p is not in [0, 1].
double sample_quantile(std::vector<double> values, double p);

/// sample_quantile() at each of `p`, from one sorted copy; the result is in the order of `p`.
/// @throws InvalidArgument as sample_quantile(), for any element of p.
std::vector<double> sample_quantiles(std::vector<double> values, const std::vector<double>& p);

/// Spearman's rank correlation: the Pearson correlation of ranks() of x and of y (ties get
/// their average rank), in [-1, 1]. Empty (undefined, not 0) when x or y is constant.
/// @throws InvalidArgument when the sizes differ, are below 2, or a value is NaN.
std::optional<double> spearman(const std::vector<double>& x, const std::vector<double>& y);

/// A rank correlation with what it rests on: how many pairs, its two-sided p-value and an
/// interval.
struct RankCorrelation {
  double rho = 0.0;    ///< Spearman's ρ, in [-1, 1].
  std::size_t n = 0;   ///< The pairs it rests on.
  double p_value = 1;  ///< Two-sided, against ρ = 0 (see spearman_test()).
  Interval interval;   ///< The interval of ρ at the confidence asked (Fisher's z).
};

/// Spearman's ρ of x and y with its two-sided p-value and confidence interval.
///
/// The p-value is SciPy's (`scipy.stats.spearmanr`): t = ρ √((n − 2) / (1 − ρ²)) referred to
/// Student's t with n − 2 degrees of freedom, i.e. p = I_{1−ρ²}((n − 2)/2, 1/2); 0 when
/// |ρ| = 1. The interval is Fisher's: tanh(atanh ρ ± z √(1.06 / (n − 3))), with z the normal
/// quantile of the confidence and 1.06 the variance correction of Fieller, Hartley and
/// Pearson (1957) for Spearman's ρ; [-1, 1] at n = 3, the point ρ when |ρ| = 1.
/// @returns empty (undefined) when there are fewer than 3 pairs or x or y is constant.
/// @throws InvalidArgument when the sizes differ, a value is NaN, or confidence is not in
///         (0, 1).
std::optional<RankCorrelation> spearman_test(const std::vector<double>& x,
                                             const std::vector<double>& y,
                                             double confidence = 0.95);

/// Whether a p-value is significant at `alpha` after a Bonferroni correction over `tests`
/// hypotheses: p · tests < alpha. False when tests is 0.
bool bonferroni_significant(double p_value, std::size_t tests, double alpha = 0.05);

/// The 1-based ranks of x, ties sharing the average of their ranks ({10, 20, 10} → {1.5, 3, 1.5}).
/// @throws InvalidArgument when a value is NaN.
std::vector<double> ranks(const std::vector<double>& x);

}  // namespace smc::study
