#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/verdict.h>
#include <algorithm>
#include <cmath>
#include <functional>

namespace smc {

void validate(const SettleOptions& o) {
  if (!(o.error_band >= 0.0 && o.error_band < 1.0)) {
    throw ParameterError("settling", "error_band",
                         "must lie in [0, 1), a fraction of the command, got " +
                             format_number(o.error_band) + "; e.g. 0.02");
  }
  if (!(o.rate_band >= 0.0 && o.rate_band <= 1.0)) {
    throw ParameterError("settling", "rate_band",
                         "must lie in [0, 1] (1 turns the rate test off), got " +
                             format_number(o.rate_band) + "; e.g. 0.02");
  }
}

namespace {

// value / band, finite: 1e6 at most (and for any excess over a band of zero).
double ratio(double value, double band) {
  constexpr double kMost = 1e6;
  if (value <= band) return band > 0.0 ? value / band : 0.0;
  return band > 0.0 ? std::min(value / band, kMost) : kMost;
}

}  // namespace

Settling settling(const SimulationResult& result, const SettleOptions& o) {
  if (result.outcome != Outcome::kCompleted) return {false, "the run did not complete", 1e6};
  const Metrics& m = result.metrics;
  const std::string window =
      "over the final window (t >= " + format_number(m.final_window_start) + " s)";
  Settling out{true, {}, 0.0};
  const auto fail = [&](double excess, const std::function<std::string()>& reason) {
    out.excess = std::max(out.excess, excess);
    if (excess > 1.0 && out.settled) {
      out.settled = false;
      out.reason = reason();
    }
  };
  bool held = true, error_off = false;
  for (const ErrorMetrics& e : m.tracking) {
    const double scale = std::max(e.command_max_abs, e.max_abs);
    const double band = o.error_band * scale;
    const std::string unit = e.unit.empty() ? "" : " " + e.unit;
    error_off = error_off || ratio(e.max_abs_final, band) > 1.0;
    fail(ratio(e.max_abs_final, band), [&] {
      return e.name + " is up to " + format_number(e.max_abs_final, 3) + unit +
             " off its command " + window + ", outside the band +-" + format_number(band, 3) +
             unit + " (settling.error_band = " + format_number(100.0 * o.error_band) + "% of " +
             format_number(scale, 3) + unit + ")";
    });
    held = held && e.command_range_final <= 1e-12 * std::max(1.0, e.command_max_abs);
  }
  if (!held) return out;
  bool at_rest = true;
  for (const ErrorMetrics& x : m.states) {
    // Rounding-level motion is rest, whatever the peak.
    const double floor = 1e-9 * std::max(1.0, x.max_abs) / std::max(m.duration, 1e-300);
    // The rest test of a steady offset uses the default band when the user turned it off.
    const double band = o.rate_band >= 1.0 ? SettleOptions{}.rate_band : o.rate_band;
    at_rest = at_rest && x.max_rate_final <= std::max(band * x.max_rate, floor);
    if (o.rate_band >= 1.0) continue;
    const double allowed = std::max(o.rate_band * x.max_rate, floor);
    fail(ratio(x.max_rate_final, allowed), [&] {
      const std::string per_s = (x.unit.empty() ? "" : " " + x.unit) + "/s";
      return "state '" + x.name + "' still moves at up to " + format_number(x.max_rate_final, 3) +
             per_s + " " + window + ", above " + format_number(100.0 * o.rate_band) +
             "% of its peak rate " + format_number(x.max_rate, 3) + per_s +
             " (settling.rate_band): it drifts, oscillates or chatters";
    });
  }
  out.steady_offset = error_off && at_rest;
  return out;
}

}  // namespace smc
