#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/metrics.h>
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/band_counter.h"
#include "sim/power_spectrum.h"

namespace smc {

void validate(const MetricOptions& o) {
  if (!(o.chatter_cutoff_hz > 0.0) || !std::isfinite(o.chatter_cutoff_hz)) {
    throw ParameterError(
        "metrics", "chatter_cutoff_hz",
        "must be > 0 and finite, got " + format_number(o.chatter_cutoff_hz) + "; e.g. 10");
  }
  if (!(o.reaching_epsilon >= 0.0) || !std::isfinite(o.reaching_epsilon)) {
    throw ParameterError("metrics", "reaching_epsilon",
                         "must be >= 0 and finite (0: relative, see reaching_tolerance), got " +
                             format_number(o.reaching_epsilon));
  }
  if (!(o.reaching_tolerance > 0.0 && o.reaching_tolerance < 1.0)) {
    throw ParameterError(
        "metrics", "reaching_tolerance",
        "must lie in (0, 1), got " + format_number(o.reaching_tolerance) + "; e.g. 0.01");
  }
  if (!(o.switch_band >= 0.0 && o.switch_band < 1.0)) {
    throw ParameterError("metrics", "switch_band",
                         "must lie in [0, 1), a fraction of max ||s||, got " +
                             format_number(o.switch_band) +
                             "; e.g. 1e-9 (0 counts every change of sign)");
  }
  if (!(o.final_window > 0.0 && o.final_window <= 1.0)) {
    throw ParameterError("settling", "window",
                         "must lie in (0, 1], a fraction of the run, got " +
                             format_number(o.final_window) + "; e.g. 0.2");
  }
  if (!(o.settling_band >= 0.0 && o.settling_band < 1.0)) {
    throw ParameterError("settling", "error_band",
                         "must lie in [0, 1), a fraction of the command, got " +
                             format_number(o.settling_band) + "; e.g. 0.02");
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

long long band_crossings(const Eigen::Ref<const Eigen::RowVectorXd>& s, double band) {
  detail::BandCounter count;
  for (Eigen::Index c = 0; c < s.size(); ++c) count.add(s(c), band);
  return count.switches;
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
