#include "sim/chatter_window.h"

#include <string>

#include "sim/band_counter.h"

namespace smc::detail {

namespace {

double per_second(double amount, const ChatterWindow& w) {
  return w.seconds > 0.0 ? amount / w.seconds : 0.0;
}

}  // namespace

void input_chatter(const ControlSeries& u, Eigen::Index j, const ChatterWindow& w, double T,
                   double Ts, const MetricOptions& options, InputMetrics& in) {
  const long long count = u.cols();
  const long long window = count - w.from;
  const auto row = u.row(j);
  const auto variation = [&](long long from, long long n) {
    return n > 1 ? (row.segment(from + 1, n - 1) - row.segment(from, n - 1)).cwiseAbs().sum() : 0.0;
  };
  in.total_variation_rate_run = variation(0, count) / T;
  in.total_variation_rate = per_second(variation(w.from, window), w);
  if (!options.spectral) return;
  if (options.spectral_run) in.high_frequency_fraction_run = 0.0;
  if (count < 2) return;
  // An input that moves by less than the floor (switch_band of its peak) is still to rounding:
  // the share of its power is the share of rounding noise, not chatter.
  const double floor = options.switch_band * row.cwiseAbs().maxCoeff();
  const auto share = [&](long long from, long long n) {
    if (n < 2) return 0.0;
    const auto part = row.segment(from, n);
    if (part.maxCoeff() - part.minCoeff() <= floor) return 0.0;
    return high_frequency_fraction(part.transpose(), Ts, options.chatter_cutoff_hz);
  };
  if (options.spectral_run) in.high_frequency_fraction_run = share(0, count);
  in.high_frequency_fraction = share(w.from, window);
}

SlidingMetrics sliding_chatter(const ControlSeries& s, Eigen::Index i, const ChatterWindow& w,
                               double T, double band) {
  SlidingMetrics sm;
  sm.name = "s" + std::to_string(i + 1);
  const auto row = s.row(i);
  const long long count = s.cols();
  sm.max_abs = count > 0 ? row.cwiseAbs().maxCoeff() : 0.0;
  // band_crossings() of the run and of the window (a suffix of it) in one pass: the window's
  // count starts afresh at w.from.
  BandCounter run, window;
  for (long long c = 0; c < count; ++c) {
    run.add(row(c), band);
    if (c >= w.from) window.add(row(c), band);
  }
  sm.sign_switch_rate_run = static_cast<double>(run.switches) / T;
  sm.sign_switch_rate = per_second(static_cast<double>(window.switches), w);
  return sm;
}

}  // namespace smc::detail
