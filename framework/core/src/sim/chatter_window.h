#pragma once
// The chatter metrics of a run from its control records: over the chatter window (from the
// reaching instant on, or the final window when s never reaches) and over the whole run.
// Internal to the simulator.

#include <smc/core/metrics.h>
#include <Eigen/Core>

namespace smc::detail {

/// Rows of per-channel control samples (one row a channel), as the simulator records them.
using ControlSeries =
    Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0,
               Eigen::OuterStride<>>;

/// Where the window starts and how long it lasts.
struct ChatterWindow {
  long long from = 0;    ///< Its first control sample.
  double seconds = 0.0;  ///< From its first sample to the end of what flew.
};

/// The total variation rates and high-frequency shares of `u` (sampled every Ts over a run of T
/// seconds) into `in`, which has the rest of its metrics.
void input_chatter(const ControlSeries& u, Eigen::Index j, const ChatterWindow& w, double T,
                   double Ts, const MetricOptions& options, InputMetrics& in);

/// Max |s_i| and the band crossings of s_i (band `band`) over the window and the whole run.
SlidingMetrics sliding_chatter(const ControlSeries& s, Eigen::Index i, const ChatterWindow& w,
                               double T, double band);

}  // namespace smc::detail
