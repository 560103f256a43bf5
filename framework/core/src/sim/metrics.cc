#include <smc/base/error.h>
#include <smc/core/metrics.h>
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/power_spectrum.h"

namespace smc {

void validate(const MetricOptions& o) {
  if (!(o.chatter_cutoff_hz > 0.0) || !std::isfinite(o.chatter_cutoff_hz)) {
    throw InvalidArgument("metrics.chatter_cutoff_hz must be > 0 and finite");
  }
  if (!(o.reaching_epsilon >= 0.0) || !std::isfinite(o.reaching_epsilon)) {
    throw InvalidArgument("metrics.reaching_epsilon must be >= 0 and finite (0: relative)");
  }
  if (!(o.reaching_tolerance > 0.0 && o.reaching_tolerance < 1.0)) {
    throw InvalidArgument("metrics.reaching_tolerance must lie in (0, 1), e.g. 0.01");
  }
  if (!(o.final_window > 0.0 && o.final_window <= 1.0)) {
    throw InvalidArgument("settling.window must lie in (0, 1], a fraction of the run, e.g. 0.2");
  }
}

std::optional<Eigen::Index> reaching_index(const Eigen::Ref<const Eigen::VectorXd>& norms,
                                           double epsilon) {
  Eigen::Index last_out = -1;
  for (Eigen::Index k = 0; k < norms.size(); ++k) {
    if (norms(k) > epsilon) last_out = k;
  }
  if (last_out + 1 >= norms.size()) return std::nullopt;
  return last_out + 1;
}

SlidingMetrics sliding_metrics(std::string name, const Eigen::Ref<const Eigen::RowVectorXd>& s,
                               double T) {
  SlidingMetrics sm;
  sm.name = std::move(name);
  double previous = 0.0;
  long long switches = 0;
  for (Eigen::Index c = 0; c < s.size(); ++c) {
    const double v = s(c);
    sm.max_abs = std::max(sm.max_abs, std::abs(v));
    if (v != 0.0) {
      if (previous != 0.0 && (v > 0.0) != (previous > 0.0)) ++switches;
      previous = v;
    }
  }
  sm.sign_switch_rate = static_cast<double>(switches) / T;
  return sm;
}

double high_frequency_fraction(const Eigen::Ref<const Eigen::VectorXd>& x, double Ts,
                               double cutoff_hz) {
  const Eigen::Index n = x.size();
  if (n < 2) return 0.0;
  std::size_t padded = 1;
  while (padded < static_cast<std::size_t>(n)) padded *= 2;
  // Buffers kept per thread: the runs of a study reuse them instead of faulting in fresh pages.
  thread_local std::vector<double> signal;
  thread_local std::vector<double> power;
  signal.resize(padded);
  power.resize(padded / 2 + 1);
  const double mean = x.mean();
  for (Eigen::Index i = 0; i < n; ++i) signal[static_cast<std::size_t>(i)] = x(i) - mean;
  std::fill(signal.begin() + n, signal.end(), 0.0);
  detail::power_spectrum(signal.data(), padded, power.data());
  // One-sided periodogram: bins 1..padded/2 at f_k = k / (padded Ts).
  double total = 0.0;
  double high = 0.0;
  for (std::size_t k = 1; k <= padded / 2; ++k) {
    const double weight = (k == padded / 2) ? 1.0 : 2.0;
    const double p = weight * power[k];
    total += p;
    if (static_cast<double>(k) / (static_cast<double>(padded) * Ts) > cutoff_hz) high += p;
  }
  return total > 0.0 ? high / total : 0.0;
}

}  // namespace smc
