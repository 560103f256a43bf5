#pragma once
// The state of a Simulation in progress, shared by its stepping (simulation.cc) and its
// metrics at the end (simulation_finish.cc). Internal to the simulator.

#include <smc/base/format.h>
#include <smc/core/simulation.h>
#include <algorithm>
#include <cmath>
#include <optional>

#include "sim/error_sums.h"
#include "sim/perturbed.h"
#include "sim/record_buffer.h"
#include "sim/running_metrics.h"

namespace smc {

struct Simulation::State {
  const Plant& plant;
  Controller& controller;
  std::vector<TrackedReference> refs;
  SimulationOptions opt;
  MetricOptions metric_opt;
  PlantInfo info;
  std::unique_ptr<Integrator> integrator;
  std::optional<detail::NoiseGenerator> noise;        // w, when the options have it.
  std::unique_ptr<detail::DisturbedPlant> disturbed;  // The plant with v, when given.
  // Output feedback: the estimator, the sensors' C and per-output noise, y and x̂.
  Estimator* estimator = nullptr;
  Eigen::MatrixXd C;
  std::optional<detail::NoiseGenerator> output_noise;
  Eigen::VectorXd y_clean, y, x_hat, signals;
  long long sensor_every = 1;  // The sensor period in control periods.
  long long next_sensor = 0;   // The control sample of the next reading.
  // The estimation error x̂ − x at the control instants, per state; and per input the actuator
  // fault: the estimator's fault_<input> signal (at fault_signal, or −1: f̂ = 0) against the
  // disturbance that enters that input (or 0), from the second control instant on.
  detail::ErrorSums estimation_error, fault_error;
  std::vector<Eigen::Index> fault_signal;

  Eigen::Index n, m, p, ns;
  long long steps = 0;          // N: t_final = N dt.
  long long control_every = 1;  // Control period in steps.
  long long k = 0;              // Index of the current instant t_k = k dt.
  long long next_sample = 0;    // The next control instant, and the next logged one: counted,
  long long next_log = 0;       // not k % every, a division at every step.
  bool finished = false;

  Eigen::VectorXd x, x_previous, measured, u, s, r, actual, lower, upper;
  // With a computation delay: what the controller commands, and the commands still in flight
  // (one column per pending sample, the oldest at `delay_head`).
  Eigen::VectorXd commanded;
  Eigen::MatrixXd in_flight;
  Eigen::Index delay_head = 0;
  Eigen::VectorXd x_op;  // The operating state the state metrics measure from.
  // Views of x, u, s, r bound once they are sized (bind()) for the controller: binding a Ref
  // per call costs a construction and destruction. (The plant's `actual` gets a fresh Map: see
  // sample_metrics().)
  struct Views {
    Eigen::Ref<const Eigen::VectorXd> x, seen, u, r;  // seen: x as the controller measures it.
    Eigen::Ref<Eigen::VectorXd> u_out, s_out;
    Eigen::Ref<const Eigen::VectorXd> y;  // The estimator's: y in, x̂ and its signals out.
    Eigen::Ref<Eigen::VectorXd> x_hat_out, signals_out;
  };
  std::optional<Views> views;
  SimulationResult result;

  long long control_samples = 0;
  detail::RecordBuffer records;
  long long record_count = 0;     // Room per channel: the run's control instants.
  double* record_norm = nullptr;  // filled by finish().
  double* record_u = nullptr;     // m series, one per input (contiguous: read without copies).
  double* record_s = nullptr;     // ns series, one per sliding variable.
  long long logged = 0;
  detail::RunningMetrics sums;        // The per-instant metrics.
  std::vector<Eigen::Index> tracked;  // The state each reference tracks.
  long long final_from = 0;           // The first instant of the final window.
  double inv_dt = 0.0;                // 1 / dt, divided once.

  State(const Plant& pl, Controller& c, std::vector<TrackedReference> rs,
        const SimulationOptions& o, const MetricOptions& mo)
      : plant(pl), controller(c), refs(std::move(rs)), opt(o), metric_opt(mo) {}

  void setup_estimator(Estimator* estimator);  // simulation.cc

  double time(long long i) const { return static_cast<double>(i) * opt.dt; }

  void bind() {
    views.emplace(Views{x,
                        estimator ? x_hat
                        : noise   ? measured
                                  : x,
                        u, r, in_flight.cols() > 0 ? commanded : u, s, y, x_hat, signals});
  }

  // At a sensor instant y = C (x + w) + v; then x̂ from y and the input the plant received over
  // the last period (u: with a delay, the command that arrived).
  void estimate() {
    const bool fresh = control_samples == next_sensor;
    if (fresh) {
      if (noise) noise->measure(x, measured);
      y_clean.noalias() = C * (noise ? measured : x);
      if (output_noise) {
        output_noise->measure(y_clean, y);
      } else {
        y = y_clean;
      }
      next_sensor += sensor_every;
    }
    estimator->sample(views->y, fresh, views->u, control_every * opt.dt, views->x_hat_out,
                      views->signals_out);
    const bool in_final = k >= final_from;
    for (Eigen::Index i = 0; i < n; ++i) estimation_error.add(i, x_hat(i) - x(i), in_final);
    estimation_error.count_instant(in_final);
    if (control_samples == 0) return;  // A fault estimate covers the period before t_k.
    const double Ts = control_every * opt.dt;
    for (Eigen::Index j = 0; j < m; ++j) {
      const Eigen::Index i = fault_signal[static_cast<std::size_t>(j)];
      // The fault held over the last period, at its midpoint (the ZOH average to O(T²)).
      const double f = opt.disturbance.active() && opt.disturbance.input == j
                           ? opt.disturbance.signal->value(time(k) - 0.5 * Ts)
                           : 0.0;
      fault_error.add(j, (i >= 0 ? signals(i) : 0.0) - f, in_final);
    }
    fault_error.count_instant(in_final);
  }

  void sample_controller() {
    if (estimator) {
      estimate();
      controller.sensed(views->y);
    } else if (noise) {
      noise->measure(x, measured);
    }
    controller.sample(views->seen, views->r, control_every * opt.dt, views->u_out, views->s_out);
    if (in_flight.cols() > 0) {  // u: the command of control_delay samples ago.
      for (Eigen::Index j = 0; j < m; ++j) {
        u(j) = in_flight(j, delay_head);
        in_flight(j, delay_head) = commanded(j);
      }
      delay_head = delay_head + 1 == in_flight.cols() ? 0 : delay_head + 1;
    }
    integrator->input_changed();
    for (Eigen::Index j = 0; j < m; ++j) record_u[j * record_count + control_samples] = u(j);
    for (Eigen::Index i = 0; i < ns; ++i) record_s[i * record_count + control_samples] = s(i);
    ++control_samples;
    next_sample += control_every;
  }

  void sample_metrics() {
    const double w = (k == 0 || k == steps) ? 0.5 * opt.dt : opt.dt;  // Trapezoid weights.
    const bool in_final = k >= final_from;
    sums.add_tracking(w, in_final, k, x.data(), tracked.data(), r.data());
    const double per_dt = k > 0 ? inv_dt : 0.0;  // No rate at t = 0.
    sums.add_states(w, in_final, per_dt, x.data(), x_previous.data(), x_op.data());
    // A fresh view: GCC copies a stored one through a 16-byte load of two 8-byte stores, which
    // misses store forwarding (a third of this function's time).
    plant.actual_inputs(views->x, views->u, Eigen::Map<Eigen::VectorXd>(actual.data(), m));
    sums.add_inputs(w, u.data(), actual.data(), lower.data(), upper.data());
  }

  void log_row() {
    if (k == next_log) next_log += opt.output_every;
    double* row = result.trajectory.data.row(logged++).data();  // Row-major: contiguous.
    *row++ = time(k);
    for (Eigen::Index i = 0; i < n; ++i) *row++ = x(i);
    for (Eigen::Index j = 0; j < m; ++j) *row++ = u(j);
    for (Eigen::Index i = 0; i < ns; ++i) *row++ = s(i);
    for (Eigen::Index i = 0; i < p; ++i) *row++ = r(i);
    for (Eigen::Index j = 0; j < m; ++j) *row++ = actual(j);
    if (!estimator) return;
    for (Eigen::Index i = 0; i < n; ++i) *row++ = x_hat(i);
    for (Eigen::Index i = 0; i < y.size(); ++i) *row++ = y(i);
    for (Eigen::Index i = 0; i < signals.size(); ++i) *row++ = signals(i);
  }

  void evaluate_references() {
    const double t = time(k);
    for (Eigen::Index i = 0; i < p; ++i) r(i) = refs[static_cast<std::size_t>(i)].signal->value(t);
  }

  // The first signal beyond ±kSignalLimit (or non-finite), described, or empty: checked
  // before the metrics take squares and sums of it.
  bool signals_bounded() const {
    bool ok = true;
    for (Eigen::Index j = 0; j < m; ++j) ok &= std::abs(u(j)) <= kSignalLimit;
    for (Eigen::Index i = 0; i < ns; ++i) ok &= std::abs(s(i)) <= kSignalLimit;
    for (Eigen::Index i = 0; i < p; ++i) ok &= std::abs(r(i)) <= kSignalLimit;
    for (Eigen::Index i = 0; i < x_hat.size(); ++i) ok &= std::abs(x_hat(i)) <= kSignalLimit;
    for (Eigen::Index i = 0; i < signals.size(); ++i) ok &= std::abs(signals(i)) <= kSignalLimit;
    return ok;
  }
  std::string unbounded_signal() const {
    const auto describe = [&](const std::string& what, double v) {
      return what + (std::isfinite(v) ? " reached " + format_number(v) : " became non-finite") +
             " at t = " + format_number(time(k)) +
             (std::isfinite(v) ? " (beyond +-" + format_number(kSignalLimit) + ")" : std::string());
    };
    for (Eigen::Index j = 0; j < m; ++j) {
      if (!(std::abs(u(j)) <= kSignalLimit)) {
        return describe("input '" + info.input_names[static_cast<std::size_t>(j)] + "'", u(j));
      }
    }
    for (Eigen::Index i = 0; i < ns; ++i) {
      if (!(std::abs(s(i)) <= kSignalLimit)) {
        return describe("sliding variable s" + std::to_string(i + 1), s(i));
      }
    }
    for (Eigen::Index i = 0; i < p; ++i) {
      if (!(std::abs(r(i)) <= kSignalLimit)) return describe("the command", r(i));
    }
    for (Eigen::Index i = 0; i < x_hat.size(); ++i) {
      if (!(std::abs(x_hat(i)) <= kSignalLimit)) {
        return describe(
            "the estimate of state '" + info.state_names[static_cast<std::size_t>(i)] + "'",
            x_hat(i));
      }
    }
    const std::vector<std::string> names =
        estimator ? estimator->signal_names() : std::vector<std::string>{};
    for (Eigen::Index i = 0; i < signals.size(); ++i) {
      if (!(std::abs(signals(i)) <= kSignalLimit)) {
        return describe("the estimator's " + names[static_cast<std::size_t>(i)], signals(i));
      }
    }
    return {};
  }

  // Metrics and log at t_k; the controller first when a control instant is due.
  void visit_instant() {
    evaluate_references();
    const bool sampled = k == next_sample && k < steps;
    if (sampled) sample_controller();
    if (!signals_bounded()) {
      if (sampled) --control_samples;  // Keep the record (and so the metrics) finite.
      stop(Outcome::kDiverged, unbounded_signal());
      return;
    }
    sample_metrics();
    if (opt.log_trajectory && (k == next_log || k == steps)) log_row();
  }

  void stop(Outcome outcome, const std::string& message) {
    result.outcome = outcome;
    result.message = message;
    result.t_end = time(k);
    finished = true;
  }
};

}  // namespace smc
