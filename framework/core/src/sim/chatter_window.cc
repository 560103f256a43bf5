#include "sim/chatter_window.h"

#include <algorithm>
#include <string>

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
  // count starts afresh (side 0) at w.from.
  int side = 0;
  int side_window = 0;
  long long run = 0;
  long long window = 0;
  const auto out_of_band = [band](double v) { return v > band ? 1 : (v < -band ? -1 : 0); };
  for (long long c = 0; c < std::min(w.from, count); ++c) {
    const int now = out_of_band(row(c));
    run += static_cast<long long>((now != 0) & (side != 0) & (now != side));
    side = now != 0 ? now : side;
  }
  for (long long c = w.from; c < count; ++c) {
    const int now = out_of_band(row(c));
    run += static_cast<long long>((now != 0) & (side != 0) & (now != side));
    window += static_cast<long long>((now != 0) & (side_window != 0) & (now != side_window));
    side = now != 0 ? now : side;
    side_window = now != 0 ? now : side_window;
  }
  sm.sign_switch_rate_run = static_cast<double>(run) / T;
  sm.sign_switch_rate = per_second(static_cast<double>(window), w);
  return sm;
}

}  // namespace smc::detail
