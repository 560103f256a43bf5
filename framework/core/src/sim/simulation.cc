#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/simulation.h>
#include <cmath>
#include <optional>

#include "sim/simulation_state.h"
#include "sim/steps.h"

namespace smc {

namespace {

using detail::multiple_of;
using detail::within;

long long logged_rows(long long steps, int every) {
  return steps / every + 1 + (steps % every != 0 ? 1 : 0);
}

}  // namespace

Simulation::Simulation(const Plant& plant, Controller& controller,
                       std::vector<TrackedReference> references, const SimulationOptions& options,
                       const MetricOptions& metric_options, Estimator* estimator)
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
  st.inv_dt = 1.0 / st.opt.dt;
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
  st.setup_estimator(estimator);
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
  if (estimator) {
    for (const auto& name : st.info.state_names) traj.columns.push_back("est_" + name);
    for (const auto& name : options.measurement.names) traj.columns.push_back("meas_" + name);
    for (const auto& name : estimator->signal_names()) traj.columns.push_back(name);
  }
  // Instants k = 0, e, 2e, ... <= steps, and the last one when it is not on that grid.
  const long long rows = options.log_trajectory ? logged_rows(st.steps, options.output_every) : 0;
  traj.data.resize(rows, static_cast<Eigen::Index>(traj.columns.size()));

  controller.reset();
  if (estimator) estimator->reset(st.x_op);
  try {
    st.visit_instant();
  } catch (const std::exception& e) {
    st.stop(Outcome::kPlantError, "at t = 0: " + std::string(e.what()));
  }
}

// The sensors and the estimator of an output-feedback run, checked against the plant.
void Simulation::State::setup_estimator(Estimator* estimator) {
  State& st = *this;
  const Measurement& meas = st.opt.measurement;
  st.controller.bind_sensors(meas.C);  // Empty for full-state feedback.
  if (!meas.active()) {
    if (estimator) {
      throw InvalidArgument(
          "simulate: an estimator is given but no measurement: give the "
          "measured outputs (SimulationOptions::measurement, [measurement])");
    }
    return;
  }
  if (!estimator) {
    throw InvalidArgument("simulate: a measurement of " + plural(meas.C.rows(), "output") +
                          " needs an estimator to rebuild the state from them");
  }
  const Eigen::Index q = meas.C.rows();
  if (estimator->num_states() != st.n || estimator->num_inputs() != st.m ||
      estimator->num_outputs() != q) {
    throw InvalidArgument(
        "simulate: the estimator is for " + plural(estimator->num_states(), "state") + ", " +
        plural(estimator->num_inputs(), "input") + " and " +
        plural(estimator->num_outputs(), "output") + "; the plant has " + plural(st.n, "state") +
        " and " + plural(st.m, "input") + " and the measurement " + plural(q, "output"));
  }
  st.estimator = estimator;
  st.C = meas.C;
  const double Ts = st.control_every * st.opt.dt;
  st.sensor_every = meas.period > 0.0 ? multiple_of(meas.period, Ts) : 1;
  if (meas.noise.active()) {
    // One seed for all noise (SimulationOptions::noise.seed), the outputs' its own stream: the
    // same seed must not give the state noise's draws.
    MeasurementNoise noise = meas.noise;
    std::uint64_t z = st.opt.noise.seed + 0x9E3779B97F4A7C15ULL;  // SplitMix64's finalizer.
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    noise.seed = z ^ (z >> 31);
    st.output_noise.emplace(noise, q, st.sensor_every * Ts);
  }
  st.y_clean = meas.C * st.x;
  st.y = st.y_clean;
  st.x_hat = st.x_op;
  st.signals = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(estimator->signal_names().size()));
  st.estimation_error.reset(st.n);
  st.fault_error.reset(st.m);
  const std::vector<std::string> signals = estimator->signal_names();
  for (const std::string& input : st.info.input_names) {
    Eigen::Index at = -1;
    for (std::size_t i = 0; i < signals.size(); ++i) {
      if (signals[i] == "fault_" + input) at = static_cast<Eigen::Index>(i);
    }
    st.fault_signal.push_back(at);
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

SimulationResult simulate(const Plant& plant, Controller& controller,
                          std::vector<TrackedReference> references,
                          const SimulationOptions& options, const MetricOptions& metric_options,
                          Estimator* estimator) {
  Simulation sim(plant, controller, std::move(references), options, metric_options, estimator);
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
