#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/simulation.h>
#include <cmath>
#include <optional>

#include "sim/chatter_window.h"
#include "sim/perturbed.h"
#include "sim/record_buffer.h"
#include "sim/running_metrics.h"
#include "sim/steps.h"

namespace smc {

namespace {

using detail::multiple_of;
using detail::within;

long long logged_rows(long long steps, int every) {
  return steps / every + 1 + (steps % every != 0 ? 1 : 0);
}

}  // namespace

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

  State(const Plant& pl, Controller& c, std::vector<TrackedReference> rs,
        const SimulationOptions& o, const MetricOptions& mo)
      : plant(pl), controller(c), refs(std::move(rs)), opt(o), metric_opt(mo) {}

  double time(long long i) const { return static_cast<double>(i) * opt.dt; }

  void bind() {
    views.emplace(Views{x, noise ? measured : x, u, r, in_flight.cols() > 0 ? commanded : u, s});
  }

  void sample_controller() {
    if (noise) noise->measure(x, measured);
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
    const double per_dt = k > 0 ? 1.0 / opt.dt : 0.0;  // No rate at t = 0.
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

Simulation::Simulation(const Plant& plant, Controller& controller,
                       std::vector<TrackedReference> references, const SimulationOptions& options,
                       const MetricOptions& metric_options)
    : state_(std::make_unique<State>(plant, controller, std::move(references), options,
                                     metric_options)) {
  State& st = *state_;
  if (!plant.configured()) throw InvalidArgument("simulate: the plant is not configured");
  st.info = plant.info();
  st.n = plant.num_states();
  st.m = plant.num_inputs();
  st.p = static_cast<Eigen::Index>(st.refs.size());
  st.ns = controller.num_sliding();
  validate(options, st.n, st.m, st.p);
  if (simulation_memory_bytes(options, st.n, st.m, st.ns, st.p) / (1024.0 * 1024.0) >
      options.max_memory_mb) {
    throw ParameterError("simulation", "max_memory_mb",
                         "this controller's " + std::to_string(st.ns) +
                             " sliding variables need more than max_memory_mb = " +
                             format_number(options.max_memory_mb) +
                             " MiB; raise it or log less often");
  }
  validate(metric_options);
  if (controller.num_states() != st.n || controller.num_inputs() != st.m ||
      controller.num_commands() != st.p) {
    throw InvalidArgument("simulate: the controller is for " +
                          std::to_string(controller.num_states()) + " states, " +
                          std::to_string(controller.num_inputs()) + " inputs and " +
                          std::to_string(controller.num_commands()) + " commands, the plant has " +
                          std::to_string(st.n) + " states and " + std::to_string(st.m) +
                          " inputs and there are " + std::to_string(st.p) + " references");
  }
  for (const TrackedReference& ref : st.refs) {
    if (ref.state < 0 || ref.state >= st.n || !ref.signal) {
      throw InvalidArgument("simulate: a reference tracks state index " +
                            std::to_string(ref.state) + " of a plant with " + std::to_string(st.n) +
                            " states");
    }
    st.tracked.push_back(ref.state);
  }
  st.steps = multiple_of(options.t_final, options.dt);
  st.control_every =
      options.control_period == 0.0 ? 1 : multiple_of(options.control_period, options.dt);
  st.integrator = find_component(integrators(), options.integrator, "integrator")
                      .build(options.integrator_parameters, st.n, options.dt);

  st.x_op = options.x_op.size() == 0 ? Eigen::VectorXd::Zero(st.n) : options.x_op;
  st.x = options.x0.size() == 0 ? st.x_op : options.x0;
  st.x_previous = st.x;
  st.measured = st.x;
  if (options.noise.active()) st.noise.emplace(options.noise, st.n, st.control_every * options.dt);
  if (options.disturbance.active()) {
    st.disturbed = std::make_unique<detail::DisturbedPlant>(plant, options.disturbance);
  }
  st.u = Eigen::VectorXd::Zero(st.m);
  if (options.u_op.size() == st.m) st.u = options.u_op;
  st.commanded = st.u;
  st.in_flight = st.u.replicate(1, options.control_delay);
  st.s = Eigen::VectorXd::Zero(st.ns);
  st.r = Eigen::VectorXd::Zero(st.p);
  st.actual = Eigen::VectorXd::Zero(st.m);
  st.bind();
  const double inf = std::numeric_limits<double>::infinity();
  st.lower = Eigen::VectorXd::Constant(st.m, -inf);
  st.upper = Eigen::VectorXd::Constant(st.m, inf);
  for (Eigen::Index j = 0; j < st.m; ++j) {
    if (!st.info.input_min.empty()) st.lower(j) = st.info.input_min[static_cast<std::size_t>(j)];
    if (!st.info.input_max.empty()) st.upper(j) = st.info.input_max[static_cast<std::size_t>(j)];
  }

  const long long control_count = (st.steps + st.control_every - 1) / st.control_every;
  st.record_count = control_count;
  // The control records, then |e| of every tracked output at every instant (the settling time).
  st.record_norm = st.records.reserve(
      static_cast<std::size_t>(control_count * (1 + st.m + st.ns) + (st.steps + 1) * st.p));
  st.record_u = st.record_norm + control_count;
  st.record_s = st.record_u + control_count * st.m;
  st.sums.reset(st.n, st.m, st.p);
  st.sums.set_error_record(st.record_s + control_count * st.ns, st.steps + 1);
  st.final_from = static_cast<long long>(
      std::ceil((1.0 - metric_options.final_window) * static_cast<double>(st.steps)));

  Trajectory& traj = st.result.trajectory;
  traj.columns.push_back("t");
  for (const auto& name : st.info.state_names) traj.columns.push_back(name);
  for (const auto& name : st.info.input_names) traj.columns.push_back(name);
  for (Eigen::Index i = 0; i < st.ns; ++i) traj.columns.push_back("s" + std::to_string(i + 1));
  for (const TrackedReference& ref : st.refs) {
    traj.columns.push_back("ref_" + st.info.state_names[static_cast<std::size_t>(ref.state)]);
  }
  for (const auto& name : st.info.input_names) traj.columns.push_back("actual_" + name);
  // Instants k = 0, e, 2e, ... <= steps, and the last one when it is not on that grid.
  const long long rows = options.log_trajectory ? logged_rows(st.steps, options.output_every) : 0;
  traj.data.resize(rows, static_cast<Eigen::Index>(traj.columns.size()));

  controller.reset();
  try {
    st.visit_instant();
  } catch (const std::exception& e) {
    st.stop(Outcome::kPlantError, "at t = 0: " + std::string(e.what()));
  }
}

Simulation::~Simulation() = default;

bool Simulation::done() const {
  return state_->finished;
}

double Simulation::progress() const {
  const State& st = *state_;
  return st.steps > 0 ? static_cast<double>(st.k) / static_cast<double>(st.steps) : 1.0;
}

void Simulation::step() {
  State& st = *state_;
  if (st.finished) return;
  try {
    // u is finite here: visit_instant() stops the run on an unbounded or non-finite input.
    std::copy_n(st.x.data(), st.n, st.x_previous.data());
    const Plant& truth = st.disturbed ? *st.disturbed : st.plant;
    st.integrator->advance(truth, st.time(st.k), st.time(st.k + 1), st.u, st.x);
    ++st.k;
    if (!within(st.x, st.opt.divergence_limit)) {
      Eigen::Index worst = 0;
      const bool finite = st.x.allFinite();
      if (finite)
        st.x.cwiseAbs().maxCoeff(&worst);
      else
        for (worst = 0; worst < st.n && std::isfinite(st.x(worst)); ++worst) {
        }
      st.stop(
          Outcome::kDiverged,
          "state '" + st.info.state_names[static_cast<std::size_t>(worst)] + "' " +
              (finite ? "left +-" + format_number(st.opt.divergence_limit) : "became non-finite") +
              " at t = " + format_number(st.time(st.k)));
      return;
    }
    st.visit_instant();
    if (st.k == st.steps) {
      st.result.t_end = st.time(st.k);
      st.finished = true;
    }
  } catch (const std::exception& e) {
    st.stop(Outcome::kPlantError, "plant '" + st.info.name + "' failed at t = " +
                                      format_number(st.time(st.k)) + ": " + e.what());
  }
}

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
  for (long long c = 0; c < cs; ++c) {
    norms[c] = control_s.col(c).norm();
    max_norm = std::max(max_norm, norms[c]);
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
  return std::move(res);
}

SimulationResult simulate(const Plant& plant, Controller& controller,
                          std::vector<TrackedReference> references,
                          const SimulationOptions& options, const MetricOptions& metric_options) {
  Simulation sim(plant, controller, std::move(references), options, metric_options);
  while (!sim.done()) sim.step();
  return sim.finish();
}

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::kCompleted:
      return "completed";
    case Outcome::kDiverged:
      return "diverged";
    case Outcome::kPlantError:
      return "plant_error";
  }
  return "unknown";
}

}  // namespace smc
