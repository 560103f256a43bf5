#pragma once
/// @file sampling.h
/// Random and Latin hypercube sampling of uncertain parameters for Monte Carlo studies: marginal
/// distributions, an optional Gaussian-copula correlation, and draws that depend only on
/// (seed, index), so that any thread may draw any sample in any order and get the same numbers
/// on every machine (no std:: distributions, whose output is not portable).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace smc::study {

/// The family of a parameter's marginal distribution.
enum class DistributionKind { kUniform, kNormal, kTruncatedNormal, kLogUniform };

/// "uniform", "normal", "truncated_normal" or "log_uniform".
const char* to_string(DistributionKind kind);

/// A marginal distribution. Which fields are read depends on `kind`:
/// uniform [min, max]; log_uniform [min, max] with 0 < min (uniform in log); normal (mean, std);
/// truncated_normal (mean, std) restricted to [min, max].
struct Distribution {
  DistributionKind kind = DistributionKind::kUniform;
  double min = 0.0;   ///< lower bound (uniform, log_uniform, truncated_normal)
  double max = 1.0;   ///< upper bound (uniform, log_uniform, truncated_normal)
  double mean = 0.0;  ///< mean of the (untruncated) normal (normal, truncated_normal)
  double std = 1.0;   ///< standard deviation of the (untruncated) normal (normal, truncated_normal)
};

/// Checks a distribution.
/// @throws InvalidArgument naming the field and the fix: a non-finite field (any of the four, read
///         or not); an unknown kind; for the bounded kinds min >= max (bounds in
///         the wrong order); std < 0 (normal) or std <= 0 (truncated_normal; std == 0 is allowed
///         for normal, a constant); log_uniform min <= 0; a truncated normal whose [min, max]
///         holds less than 1e-300 of the normal's probability (no sample can be drawn reliably).
void validate(const Distribution& d);

/// Quantile (inverse CDF) of `d` at p. The result lies in [min, max] for the bounded kinds.
/// @throws InvalidArgument when p is not in the open interval (0, 1), or as validate(d).
double inverse_cdf(const Distribution& d, double p);

/// Standard normal quantile Φ⁻¹(p), to about full double accuracy (relative error ~1e-15, also
/// in the tails): Acklam's rational approximation refined by one Halley step on std::erfc.
/// Returns -inf at p == 0 and +inf at p == 1.
/// @throws InvalidArgument when p is NaN or outside [0, 1].
double normal_inverse_cdf(double p);

/// Standard normal CDF Φ(z) = erfc(-z/√2)/2 (accurate relative to its value in the lower tail).
double normal_cdf(double z);

/// What to sample: the parameters' marginals, their dependence, the design and its size.
///
/// Correlation is a Gaussian copula: independent normal scores z are mixed as y = L z (L the
/// Cholesky factor of `correlation`) and each y_j goes through Φ and the marginal's quantile.
/// `correlation` is therefore the Pearson correlation of the normal scores y, not the rank
/// (Spearman) correlation of the values, which is (6/π)·asin(ρ/2) (slightly smaller in
/// magnitude). With a correlation and Latin hypercube, the strata are those of the independent
/// scores z; the correlated marginals are then not exactly stratified.
struct SamplingPlan {
  std::vector<Distribution> parameters;  ///< one marginal per parameter (may be empty)
  /// Empty: independent parameters. Else d×d, symmetric, unit diagonal, positive definite.
  Eigen::MatrixXd correlation;
  bool latin_hypercube = false;  ///< stratify each dimension into `samples` equal-probability bins
  std::uint64_t seed = 0;        ///< the whole randomness of the plan
  std::size_t samples = 0;       ///< number of samples, > 0 (≤ 2^32 with Latin hypercube)
};

/// Checks a plan.
/// @throws InvalidArgument: samples == 0; Latin hypercube with more than 2^32 samples;
///         correlation of the wrong size, non-finite, not symmetric, diagonal not 1, an entry
///         outside [-1, 1], or not positive definite; and every Distribution as validate(), the
///         message prefixed "parameter i: ".
void validate(const SamplingPlan& plan);

/// Draws the samples of a plan. Sample i is a function of (seed, i) only: the same values
/// whatever order or thread samples are drawn in, in every Sampler of the same plan, and (for
/// plain random sampling) whatever `samples` is; with Latin hypercube the strata depend on
/// `samples`. Immutable after construction; draw() is safe to call from many threads at once.
class Sampler {
 public:
  /// Validates the plan and precomputes the Cholesky factor and, for Latin hypercube, one
  /// permutation of the strata per dimension (4·samples·dimension bytes).
  /// @throws InvalidArgument as validate(plan).
  explicit Sampler(SamplingPlan plan);

  /// Number of samples of the plan.
  std::size_t size() const { return plan_.samples; }
  /// Number of parameters.
  std::size_t dimension() const { return plan_.parameters.size(); }

  /// Writes sample `index` into `values` (resized to dimension()): values[j] for parameter j.
  /// @throws InvalidArgument when index >= size().
  void draw(std::size_t index, std::vector<double>& values) const;

  /// The validated plan.
  const SamplingPlan& plan() const { return plan_; }

 private:
  SamplingPlan plan_;
  Eigen::MatrixXd cholesky_;  // lower factor; empty when the parameters are independent
  std::vector<std::vector<std::uint32_t>> strata_;  // per dimension: sample -> stratum (LHS)
};

}  // namespace smc::study
