#pragma once
/// @file metrics.h
/// Metrics of a closed-loop run: tracking, reaching, saturation, effort and chatter. The
/// definitions (with units) are in the README, "Metrics".

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace smc {

/// Options of the metrics.
struct MetricOptions {
  /// ‖s‖ ≤ ε defines the sliding mode. If > 0 this absolute ε is used; otherwise
  /// ε = reaching_tolerance · max_t ‖s(t)‖.
  double reaching_epsilon = 0.0;
  double reaching_tolerance = 0.01;  ///< Relative ε when reaching_epsilon is 0; in (0, 1).
  double chatter_cutoff_hz = 10.0;   ///< Power above this frequency counts as chatter; > 0.
  /// The final window, a fraction of the run in (0, 1]: the `*_final` metrics and the settled
  /// verdict look at t ≥ (1 − final_window) T.
  double final_window = 0.2;
  /// Compute chatter.inputs.*.high_frequency_fraction (an FFT of every input's record). A
  /// study whose objective and constraints do not read it turns it off; it is then 0.
  bool spectral = true;
};

/// @throws InvalidArgument naming the option (metrics.chatter_cutoff_hz, reaching_epsilon,
///         reaching_tolerance, settling.window) that is out of range.
void validate(const MetricOptions& options);

/// Error metrics of one signal (a tracking error e = x_out − r, or a state's deviation
/// x_i − x_op,i from the operating point),
/// sampled at every integration step.
struct ErrorMetrics {
  std::string name;
  std::string unit;            ///< The state's unit as the plant declares it ("" if none).
  double max_abs = 0.0;        ///< max_k |e(t_k)|.
  double iae = 0.0;            ///< ∫|e| dt (trapezoid).
  double ise = 0.0;            ///< ∫e² dt (trapezoid).
  double max_abs_final = 0.0;  ///< max |e| over the final window: what is left.
  double final = 0.0;          ///< e at the last instant of the run (signed).
  /// Tracking errors: max |r| over the run, the size of the command.
  double command_max_abs = 0.0;
  /// Tracking errors: max r − min r over the final window; 0 when the command is held there.
  double command_range_final = 0.0;
  /// States: max |x_i(t_k) − x_i(t_{k−1})| / dt over the run, the fastest the state moved.
  double max_rate = 0.0;
  /// States: the same over the final window; small against max_rate when the state is at rest.
  double max_rate_final = 0.0;
};

/// Metrics of one commanded input.
struct InputMetrics {
  std::string name;
  double saturation_fraction = 0.0;      ///< Share of instants the actual input is at a limit.
  double effort_l1 = 0.0;                ///< ∫|u| dt.
  double effort_rms = 0.0;               ///< √(∫u² dt / T).
  double total_variation_rate = 0.0;     ///< Σ|u_{k+1} − u_k| / T over control samples.
  double high_frequency_fraction = 0.0;  ///< Share of the power of u − mean(u) above the cutoff.
};

/// Metrics of one sliding variable.
struct SlidingMetrics {
  std::string name;
  double sign_switch_rate = 0.0;  ///< Sign changes of s_i per second.
  double max_abs = 0.0;
};

/// All metrics of a run.
struct Metrics {
  double duration = 0.0;               ///< T, the time simulated.
  double final_window_start = 0.0;     ///< Where the final window starts, (1 − final_window) T.
  std::vector<ErrorMetrics> tracking;  ///< e = x_out − r per tracked output.
  std::vector<ErrorMetrics> states;    ///< x_i − x_op,i: deviation from the operating point.
  std::vector<InputMetrics> inputs;
  std::vector<SlidingMetrics> sliding;
  std::optional<double> reaching_time;  ///< First t with ‖s‖ ≤ ε from then on; none if never.
  double reaching_epsilon = 0.0;        ///< The ε used.
  double chatter_cutoff_hz = 0.0;
};

/// The one definition of reaching: the index of the first sample after the last one with
/// norms(k) > epsilon, or none when the last sample is still outside (or there is none).
std::optional<Eigen::Index> reaching_index(const Eigen::Ref<const Eigen::VectorXd>& norms,
                                           double epsilon);

/// The metrics of one sliding variable from its control samples `s` over a run of T seconds:
/// max |s| and the rate of sign changes (zeros skipped).
SlidingMetrics sliding_metrics(std::string name, const Eigen::Ref<const Eigen::RowVectorXd>& s,
                               double T);

/// Share of the power of x − mean(x) (sampled every `Ts` seconds) above `cutoff_hz`, from the
/// periodogram of the zero-padded signal. 0 for a constant signal.
double high_frequency_fraction(const Eigen::Ref<const Eigen::VectorXd>& x, double Ts,
                               double cutoff_hz);

}  // namespace smc
