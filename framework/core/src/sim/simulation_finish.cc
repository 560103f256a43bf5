// The metrics of a finished run, from the per-sample record: tracking, reaching, chatter.

#include <smc/core/simulation.h>
#include <algorithm>
#include <cmath>

#include "sim/chatter_window.h"
#include "sim/simulation_state.h"

namespace smc {

SimulationResult Simulation::finish() {
  State& st = *state_;
  SimulationResult& res = st.result;
  if (st.logged != res.trajectory.data.rows()) {  // Stopped early: drop the unused rows.
    res.trajectory.data.conservativeResize(st.logged, Eigen::NoChange);
  }
  Metrics& mt = res.metrics;
  mt.duration = res.t_end;
  const double T = std::max(res.t_end, st.opt.dt);
  for (Eigen::Index i = 0; i < st.p; ++i) {
    ErrorMetrics e;
    const auto state = static_cast<std::size_t>(st.refs[static_cast<std::size_t>(i)].state);
    e.name = st.info.state_names[state];
    if (!st.info.state_units.empty()) e.unit = st.info.state_units[state];
    e.max_abs = st.sums.track_max(i);
    e.iae = st.sums.track_iae(i);
    e.ise = st.sums.track_ise(i);
    e.max_abs_final = st.sums.track_final(i);
    e.final = st.sums.track_last(i);
    e.command_max_abs = st.sums.command_max(i);
    // No instant in the window (a run stopped before it): the range is unknown, not 0.
    e.command_range_final = st.sums.command_high(i) >= st.sums.command_low(i)
                                ? st.sums.command_high(i) - st.sums.command_low(i)
                                : st.sums.command_max(i);
    if (res.outcome == Outcome::kCompleted) {
      // Held: the settled verdict's test (verdict/settling.cc).
      const bool held = e.command_range_final <= 1e-12 * std::max(1.0, e.command_max_abs);
      const double held_at = st.sums.command_last(i);
      const double travel = held_at - st.sums.output_first(i);
      if (held && travel != 0.0) {
        const double past =
            travel > 0.0 ? st.sums.output_max(i) - held_at : held_at - st.sums.output_min(i);
        e.overshoot = std::max(0.0, past) / std::abs(travel);
      }
      // The settled verdict's band: a fraction of the larger of max |r| and max |e|.
      const double band =
          st.metric_opt.settling_band * std::max(st.sums.command_max(i), st.sums.track_max(i));
      const long long last_outside = st.sums.last_outside(i, st.steps + 1, band);
      if (last_outside < st.steps) e.settling_time = st.time(last_outside + 1);
    }
    mt.tracking.push_back(std::move(e));
  }
  for (Eigen::Index i = 0; i < st.n; ++i) {
    ErrorMetrics e;
    e.name = st.info.state_names[static_cast<std::size_t>(i)];
    if (!st.info.state_units.empty()) e.unit = st.info.state_units[static_cast<std::size_t>(i)];
    e.max_abs = st.sums.state_max(i);
    e.iae = st.sums.state_iae(i);
    e.ise = st.sums.state_ise(i);
    e.max_abs_final = st.sums.state_final(i);
    e.final = st.sums.state_last(i);  // Not x: a diverged run's x may be non-finite.
    e.max_rate = st.sums.rate_max(i);
    e.max_rate_final = st.sums.rate_final(i);
    mt.states.push_back(std::move(e));
  }
  mt.final_window_start = static_cast<double>(st.final_from) * st.opt.dt;
  const long long cs = st.control_samples;
  const detail::ControlSeries control_u(st.record_u, st.m, cs,
                                        Eigen::OuterStride<>(st.record_count));
  const detail::ControlSeries control_s(st.record_s, st.ns, cs,
                                        Eigen::OuterStride<>(st.record_count));
  const double Ts = st.control_every * st.opt.dt;
  // Reaching: the first control instant after the last one with ‖s‖ > ε.
  double max_norm = 0.0;
  double* norms = st.record_norm;
  // ‖s‖ of each control sample: control_s.col(c).norm() (the squares summed in order of the
  // variables, then the square root), computed a series at a time so that the sums run in
  // packets, then the roots in packets (sqrtpd rounds as sqrtsd does).
  if (st.ns == 0) {
    std::fill_n(norms, cs, 0.0);
  } else {
    const double* s0 = st.record_s;
    for (long long c = 0; c < cs; ++c) norms[c] = s0[c] * s0[c];
    for (Eigen::Index i = 1; i < st.ns; ++i) {
      const double* si = st.record_s + i * st.record_count;
      for (long long c = 0; c < cs; ++c) norms[c] += si[c] * si[c];
    }
  }
  Eigen::Map<Eigen::ArrayXd>(norms, cs) = Eigen::Map<const Eigen::ArrayXd>(norms, cs).sqrt();
  // The largest: exact in any order (the norms are non-negative and never NaN), so in packets.
  if (cs > 0) {
    max_norm = std::max(max_norm, Eigen::Map<const Eigen::VectorXd>(norms, cs).maxCoeff());
  }
  mt.reaching_epsilon = st.metric_opt.reaching_epsilon > 0.0
                            ? st.metric_opt.reaching_epsilon
                            : st.metric_opt.reaching_tolerance * max_norm;
  mt.chatter_cutoff_hz = st.metric_opt.chatter_cutoff_hz;
  const bool completed = res.outcome == Outcome::kCompleted;
  std::optional<Eigen::Index> reached;
  if (completed && cs > 0) {
    reached = reaching_index(Eigen::Map<const Eigen::VectorXd>(norms, cs), mt.reaching_epsilon);
    if (reached) mt.reaching_time = st.time(*reached * st.control_every);
  }
  // The chatter window: the control samples from the reaching instant on, or else from the
  // start of the final window of what flew (the whole final window of a completed run).
  detail::ChatterWindow window;
  if (reached) {
    window.from = *reached;
  } else {
    const long long flown = completed ? st.steps : st.k;
    const auto first = static_cast<long long>(
        std::ceil((1.0 - st.metric_opt.final_window) * static_cast<double>(flown)));
    window.from = std::min(cs, (first + st.control_every - 1) / st.control_every);
  }
  mt.chatter_window_start = st.time(window.from * st.control_every);
  window.seconds = res.t_end - mt.chatter_window_start;
  for (Eigen::Index j = 0; j < st.m; ++j) {
    InputMetrics im;
    im.name = st.info.input_names[static_cast<std::size_t>(j)];
    im.saturation_fraction =
        st.sums.samples > 0 ? st.sums.sat_count(j) / static_cast<double>(st.sums.samples) : 0.0;
    im.effort_l1 = st.sums.effort_l1(j);
    im.effort_rms = std::sqrt(st.sums.effort_sq(j) / T);
    detail::input_chatter(control_u, j, window, T, Ts, st.metric_opt, im);
    mt.inputs.push_back(std::move(im));
  }
  mt.switch_band = st.metric_opt.switch_band * max_norm;
  for (Eigen::Index i = 0; i < st.ns; ++i) {
    mt.sliding.push_back(detail::sliding_chatter(control_s, i, window, T, mt.switch_band));
  }
  if (st.estimator) {
    const auto unit = [](const std::vector<std::string>& units, Eigen::Index i) {
      return units.empty() ? std::string() : units[static_cast<std::size_t>(i)];
    };
    for (Eigen::Index i = 0; i < st.n; ++i) {
      mt.estimation.push_back(st.estimation_error.metrics(
          i, st.info.state_names[static_cast<std::size_t>(i)], unit(st.info.state_units, i)));
    }
    for (Eigen::Index j = 0; j < st.m; ++j) {  // fault_<input>: f̂ (0 without one) against f.
      mt.estimation.push_back(
          st.fault_error.metrics(j, "fault_" + st.info.input_names[static_cast<std::size_t>(j)],
                                 unit(st.info.input_units, j)));
    }
  }
  return std::move(res);
}

}  // namespace smc
