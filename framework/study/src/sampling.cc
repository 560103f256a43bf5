#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/study/sampling.h>
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

namespace smc::study {

namespace {

// ---- Normal distribution ------------------------------------------------------------------

// Φ⁻¹(p) for p in (0, 0.5]: Acklam's rational approximation (relative error 1.15e-9), then one
// Halley step on Φ(x) - p, which is accurate in the lower tail because Φ is computed from erfc.
double lower_normal_quantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  double x;
  if (p < 0.02425) {
    const double t = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4]) * t + c[5]) /
        ((((d[0] * t + d[1]) * t + d[2]) * t + d[3]) * t + 1.0);
  } else {
    const double t = p - 0.5;
    const double r = t * t;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * t /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // Halley: u = (Φ(x) - p) / φ(x); x -= u / (1 + x u / 2). Skipped where exp(x²/2) overflows
  // (p below ~1e-308, subnormal), leaving Acklam's 1e-9.
  const double e = 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  if (std::isfinite(u)) x -= u / (1.0 + 0.5 * x * u);
  return x;
}

// Φ⁻¹ of a probability given with its complement q = 1 - p (both accurate): the smaller side
// is used, so that neither tail loses digits.
double normal_score(double p, double q) {
  return p <= 0.5 ? lower_normal_quantile(p) : -lower_normal_quantile(q);
}

// ---- Truncated normal -----------------------------------------------------------------------

// The standardized bounds [a, b] in the frame where a <= 0 (reflected when both bounds lie
// right of the mean, so that every Φ below is of a non-positive argument or a complement).
struct Truncation {
  bool reflected = false;
  double a = 0.0, b = 0.0;
  double lower_tail = 0.0;  // Φ(a)
  double upper_tail = 0.0;  // 1 - Φ(b) = Φ(-b)
  double mass = 0.0;        // Φ(b) - Φ(a)
};

Truncation truncation(const Distribution& d) {
  Truncation t;
  t.a = (d.min - d.mean) / d.std;
  t.b = (d.max - d.mean) / d.std;
  if (t.a > 0.0) {
    t.reflected = true;
    t.a = -std::exchange(t.b, -t.a);
  }
  t.lower_tail = normal_cdf(t.a);
  t.upper_tail = normal_cdf(-t.b);
  t.mass = t.b <= 0.0 ? normal_cdf(t.b) - t.lower_tail : 1.0 - t.lower_tail - t.upper_tail;
  return t;
}

double truncated_normal_quantile(const Distribution& d, double p, double q) {
  const Truncation t = truncation(d);
  if (t.reflected) std::swap(p, q);
  // Below a: lower_tail + p·mass; above b: upper_tail + q·mass. Invert the smaller side.
  const double below = t.lower_tail + p * t.mass;
  double x = below <= 0.5 ? lower_normal_quantile(below)
                          : -lower_normal_quantile(t.upper_tail + q * t.mass);
  x = std::clamp(x, t.a, t.b);
  if (t.reflected) x = -x;
  return std::clamp(d.mean + d.std * x, d.min, d.max);
}

// ---- Quantiles --------------------------------------------------------------------------------

// Quantile of a valid distribution at p, with q = 1 - p given accurately.
double quantile(const Distribution& d, double p, double q) {
  switch (d.kind) {
    case DistributionKind::kUniform:
      return std::clamp(q * d.min + p * d.max, d.min, d.max);
    case DistributionKind::kNormal:
      return d.mean + d.std * normal_score(p, q);
    case DistributionKind::kTruncatedNormal:
      return truncated_normal_quantile(d, p, q);
    case DistributionKind::kLogUniform: {
      const double la = std::log(d.min), lb = std::log(d.max);
      return std::clamp(std::exp(q * la + p * lb), d.min, d.max);
    }
  }
  return d.mean;  // unreachable for a validated distribution
}

// ---- Randomness -----------------------------------------------------------------------------

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
constexpr std::uint64_t kValueStream = 0x5851f42d4c957f2dULL;
constexpr std::uint64_t kPermutationStream = 0x14057b7ef767814fULL;

// The splitmix64 finalizer: a bijection of 64-bit words with good avalanche.
std::uint64_t mix(std::uint64_t x) {
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t hash(std::uint64_t seed, std::uint64_t stream, std::uint64_t a, std::uint64_t b) {
  std::uint64_t h = mix(seed + stream);
  h = mix(h ^ mix(a + kGolden));
  return mix(h ^ mix(b + 2 * kGolden));
}

// A uniform in the open interval (0, 1): k·2⁻⁵³ for k in [1, 2⁵³), so that 1 - u is exact too.
double uniform(std::uint64_t seed, std::uint64_t index, std::uint64_t dim) {
  std::uint64_t h = hash(seed, kValueStream, index, dim);
  while ((h >> 11) == 0) h = mix(h + kGolden);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// A splitmix64 stream for shuffling.
class Stream {
 public:
  explicit Stream(std::uint64_t state) : state_(state) {}
  std::uint64_t next() { return mix(state_ += kGolden); }
  // Unbiased in [0, n), n > 0: reject the low values that would favour small residues.
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t threshold = (0 - n) % n;
    std::uint64_t r = next();
    while (r < threshold) r = next();
    return r % n;
  }

 private:
  std::uint64_t state_;
};

// ---- Checks ---------------------------------------------------------------------------------

void require_finite(double value, const char* field) {
  if (!std::isfinite(value)) {
    throw InvalidArgument(std::string(field) + " = " + format_number(value) +
                          " is not finite; give a finite number");
  }
}

void require_ordered(const Distribution& d) {
  if (d.min >= d.max) {
    throw InvalidArgument(std::string(to_string(d.kind)) + ": min = " + format_number(d.min) +
                          " must be below max = " + format_number(d.max) +
                          (d.min > d.max ? " (bounds in the wrong order; swap them)"
                                         : " (an empty range; widen it)"));
  }
}

constexpr double kMinimumMass = 1e-300;
constexpr double kTolerance = 1e-12;
constexpr std::size_t kMaxLatinSamples = std::size_t{1} << 32;

}  // namespace

const char* to_string(DistributionKind kind) {
  switch (kind) {
    case DistributionKind::kUniform:
      return "uniform";
    case DistributionKind::kNormal:
      return "normal";
    case DistributionKind::kTruncatedNormal:
      return "truncated_normal";
    case DistributionKind::kLogUniform:
      return "log_uniform";
  }
  return "unknown";
}

double normal_cdf(double z) {
  return 0.5 * std::erfc(-z / std::numbers::sqrt2);
}

double normal_inverse_cdf(double p) {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw InvalidArgument("normal_inverse_cdf: p = " + format_number(p) +
                          " is not a probability; give p in [0, 1]");
  }
  if (p == 0.0) return -std::numeric_limits<double>::infinity();
  if (p == 1.0) return std::numeric_limits<double>::infinity();
  return normal_score(p, 1.0 - p);
}

void validate(const Distribution& d) {
  require_finite(d.min, "min");
  require_finite(d.max, "max");
  require_finite(d.mean, "mean");
  require_finite(d.std, "std");
  switch (d.kind) {
    case DistributionKind::kUniform:
      require_ordered(d);
      return;
    case DistributionKind::kLogUniform:
      require_ordered(d);
      if (d.min <= 0.0) {
        throw InvalidArgument("log_uniform: min = " + format_number(d.min) +
                              " must be > 0 (it is uniform in log); give a positive min or use "
                              "uniform");
      }
      return;
    case DistributionKind::kNormal:
      if (d.std < 0.0) {
        throw InvalidArgument("normal: std = " + format_number(d.std) +
                              " must be >= 0 (0 for a constant)");
      }
      return;
    case DistributionKind::kTruncatedNormal: {
      require_ordered(d);
      if (d.std <= 0.0) {
        throw InvalidArgument("truncated_normal: std = " + format_number(d.std) +
                              " must be > 0; for a constant use normal with std = 0");
      }
      const Truncation t = truncation(d);
      if (!(t.mass >= kMinimumMass)) {
        throw InvalidArgument(
            "truncated_normal: [min, max] = [" + format_number(d.min) + ", " +
            format_number(d.max) + "] holds probability " + format_number(t.mass, 3) +
            " of the normal (mean " + format_number(d.mean) + ", std " + format_number(d.std) +
            "), below " + format_number(kMinimumMass) +
            ": no sample can be drawn reliably; move mean toward the bounds, widen std or the "
            "bounds");
      }
      return;
    }
  }
  throw InvalidArgument("unknown distribution kind " + std::to_string(static_cast<int>(d.kind)) +
                        "; use uniform, normal, truncated_normal or log_uniform");
}

double inverse_cdf(const Distribution& d, double p) {
  if (!(p > 0.0 && p < 1.0)) {
    throw InvalidArgument("inverse_cdf: p = " + format_number(p) + " must lie in (0, 1)");
  }
  validate(d);
  return quantile(d, p, 1.0 - p);
}

void validate(const SamplingPlan& plan) {
  if (plan.samples == 0) {
    throw InvalidArgument("samples = 0: give at least one sample");
  }
  if (plan.latin_hypercube && plan.samples > kMaxLatinSamples) {
    throw InvalidArgument("samples = " + std::to_string(plan.samples) +
                          " exceeds 2^32, the most Latin hypercube sampling supports; use fewer "
                          "samples or plain random sampling");
  }
  for (std::size_t i = 0; i < plan.parameters.size(); ++i) {
    try {
      validate(plan.parameters[i]);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("parameter " + std::to_string(i) + ": " + e.what());
    }
  }
  const Eigen::MatrixXd& c = plan.correlation;
  if (c.size() == 0) return;
  const auto n = static_cast<Eigen::Index>(plan.parameters.size());
  if (c.rows() != n || c.cols() != n) {
    throw InvalidArgument("correlation is " + std::to_string(c.rows()) + "x" +
                          std::to_string(c.cols()) + " but there are " +
                          plural(static_cast<long long>(n), "parameter") + ": give a " +
                          std::to_string(n) + "x" + std::to_string(n) +
                          " matrix, or none for independent parameters");
  }
  const auto at = [](Eigen::Index i, Eigen::Index j) {
    return "correlation[" + std::to_string(i) + "][" + std::to_string(j) + "]";
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!std::isfinite(c(i, j))) {
        throw InvalidArgument(at(i, j) + " = " + format_number(c(i, j)) + " is not finite");
      }
    }
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (std::abs(c(i, i) - 1.0) > kTolerance) {
      throw InvalidArgument(at(i, i) + " = " + format_number(c(i, i), 17) +
                            ": the diagonal of a correlation matrix must be 1");
    }
    for (Eigen::Index j = 0; j < i; ++j) {
      if (std::abs(c(i, j) - c(j, i)) > kTolerance) {
        throw InvalidArgument(at(i, j) + " = " + format_number(c(i, j)) + " but " + at(j, i) +
                              " = " + format_number(c(j, i)) +
                              ": a correlation matrix must be symmetric");
      }
      if (std::abs(c(i, j)) > 1.0) {
        throw InvalidArgument(at(i, j) + " = " + format_number(c(i, j)) +
                              ": a correlation must lie in [-1, 1]");
      }
    }
  }
  if (c.llt().info() != Eigen::Success) {
    throw InvalidArgument(
        "correlation is not positive definite: these correlations cannot hold together (for "
        "example a and b, and b and c, strongly positive but a and c negative), or one "
        "parameter is exactly a combination of others (a correlation of +-1); weaken the "
        "off-diagonal entries or use the nearest correlation matrix");
  }
}

Sampler::Sampler(SamplingPlan plan) : plan_(std::move(plan)) {
  validate(plan_);
  if (plan_.correlation.size() > 0) cholesky_ = plan_.correlation.llt().matrixL();
  if (!plan_.latin_hypercube) return;
  const std::size_t n = plan_.samples;
  strata_.resize(dimension());
  for (std::size_t j = 0; j < dimension(); ++j) {
    std::vector<std::uint32_t>& perm = strata_[j];
    perm.resize(n);
    for (std::size_t i = 0; i < n; ++i) perm[i] = static_cast<std::uint32_t>(i);
    // Fisher-Yates.
    Stream stream(hash(plan_.seed, kPermutationStream, j, n));
    for (std::size_t i = n - 1; i > 0; --i) std::swap(perm[i], perm[stream.below(i + 1)]);
  }
}

void Sampler::draw(std::size_t index, std::vector<double>& values) const {
  if (index >= size()) {
    throw InvalidArgument("sample index " + std::to_string(index) +
                          " is out of range: the plan has " +
                          plural(static_cast<long long>(size()), "sample"));
  }
  const std::size_t d = dimension();
  values.resize(d);
  const auto n = static_cast<double>(plan_.samples);
  const auto probability = [&](std::size_t j) {  // (p, 1 - p) of parameter j, both accurate
    const double v = uniform(plan_.seed, index, j);
    if (!plan_.latin_hypercube) return std::pair{v, 1.0 - v};
    const double k = strata_[j][index];
    return std::pair{(k + v) / n, ((n - 1.0 - k) + (1.0 - v)) / n};
  };
  if (cholesky_.size() == 0) {
    for (std::size_t j = 0; j < d; ++j) {
      const auto [p, q] = probability(j);
      values[j] = quantile(plan_.parameters[j], p, q);
    }
    return;
  }
  // Gaussian copula: independent scores z, then y = L z in place (row i needs z_0..z_i only,
  // so go from the last row up), then each y_j through Φ and the marginal's quantile.
  for (std::size_t j = 0; j < d; ++j) {
    const auto [p, q] = probability(j);
    values[j] = normal_score(p, q);
  }
  for (std::size_t i = d; i-- > 0;) {
    double y = 0.0;
    for (std::size_t k = 0; k <= i; ++k) {
      y += cholesky_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) * values[k];
    }
    values[i] = y;
  }
  for (std::size_t j = 0; j < d; ++j) {
    const Distribution& dist = plan_.parameters[j];
    const double y = values[j];
    values[j] = dist.kind == DistributionKind::kNormal
                    ? dist.mean + dist.std * y
                    : quantile(dist, normal_cdf(y), normal_cdf(-y));
  }
}

}  // namespace smc::study
