#include <smc/compose/run_options.h>

#include <smc/compose/component_config.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <smc/core/metric_paths.h>
#include <smc/core/reference.h>
#include <cmath>
#include <numbers>

namespace smc::compose {

Eigen::Index state_of(const Section& s, const std::string& key, const std::string& name,
                      const PlantInfo& info) {
  if (const auto i = position_of(info.state_names, name)) return static_cast<Eigen::Index>(*i);
  throw s.error(key, no_such_name("state", name, info.state_names));
}

study::Choice read_reference(const Section& r) {
  const ReferenceComponent& kind = find_configured(r, "kind", "", references(), "reference kind");
  const std::vector<std::string> reserved = {"output", "kind"};
  study::Choice choice{kind.info.name, read_parameters(r, kind.info, reserved)};
  (void)build_configured(r, kind, reserved);  // Every value checked here.
  return choice;
}

namespace {

// A core validator's refusal of an option (component: the section, parameter: the key), located
// at that key, or at the section when the key has no value there.
ConfigError option_error(const Section& s, const ParameterError& e) {
  if (e.component() != s.name()) return s.error(e.what());
  return s.error(e.parameter(), e.detail());
}

// A per-state value: a table by state name (others 0), or one number per state.
Eigen::VectorXd per_state(const Section& s, const std::string& key, const PlantInfo& info) {
  const Eigen::Index n = static_cast<Eigen::Index>(info.state_names.size());
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  if (s.node(key).is_table()) {
    const Section by_name = s.table(key);
    for (const std::string& name : by_name.keys())
      v(state_of(by_name, name, name, info)) = by_name.number(name);
  } else {
    v = s.vector(key);
    if (v.size() != n) {
      throw s.error(key, "has " + plural(v.size(), "entry") + " for " + plural(n, "state") +
                             "; give one per state, or a table by name, e.g. { " +
                             info.state_names.front() + " = 0.01 }");
    }
  }
  if (!v.allFinite()) throw s.error(key, "must be finite");
  return v;
}

}  // namespace

MeasurementNoise read_noise(const Section& simulation, const PlantInfo& info) {
  MeasurementNoise noise;
  const Section s = simulation.table("noise");
  if (!s.present()) return noise;
  s.allow_only({"std", "bias", "bandwidth_hz", "seed"});
  if (s.has("std")) {
    noise.std = per_state(s, "std", info);
    if (noise.std.minCoeff() < 0.0) throw s.error("std", "a standard deviation must be >= 0");
  }
  if (s.has("bias")) noise.bias = per_state(s, "bias", info);
  noise.bandwidth_hz = s.number_or("bandwidth_hz", 0.0);
  if (!(noise.bandwidth_hz >= 0.0) || !std::isfinite(noise.bandwidth_hz)) {
    throw s.error("bandwidth_hz", "must be >= 0 (0: white at the control rate)");
  }
  const double seed = s.number_or("seed", 1.0);
  if (!(seed >= 0.0 && seed <= 18446744073709549568.0) || seed != std::floor(seed)) {
    throw s.error("seed", "must be a whole number >= 0");
  }
  noise.seed = static_cast<std::uint64_t>(seed);
  return noise;
}

Disturbance read_disturbance(const Section& simulation, const PlantInfo& info) {
  Disturbance d;
  const Section s = simulation.table("disturbance");
  if (!s.present()) return d;
  const ReferenceComponent& kind = find_configured(s, "kind", "", references(), "disturbance kind");
  const std::vector<std::string> reserved = {"kind", "input", "C"};
  d.signal = build_configured(s, kind, reserved);
  if (s.has("input") == s.has("C")) {
    throw s.error(std::string(s.has("C") ? "gives both input and C: keep one; " : "") +
                  "give input = \"<name>\" (v adds to that input) or C = [one entry per state] "
                  "(x' = f + C v)");
  }
  if (s.has("input")) {
    const std::string name = s.string("input");
    const auto j = position_of(info.input_names, name);
    if (!j) throw s.error("input", no_such_name("input", name, info.input_names));
    d.input = static_cast<Eigen::Index>(*j);
  } else {
    d.C = s.vector("C");
    if (d.C.size() != static_cast<Eigen::Index>(info.state_names.size())) {
      throw s.error("C", "has " + plural(d.C.size(), "entry") + " for " +
                             plural(static_cast<long long>(info.state_names.size()), "state"));
    }
    s.check_magnitude("C", d.C);
  }
  return d;
}

void read_simulation(const Section& s, const PlantInfo& info, Eigen::Index commands,
                     SimulationOptions& o, const OperatingPoint& op) {
  const Eigen::VectorXd& x_op = op.x;
  o.t_final = s.number_or("t_final", 10.0);
  o.dt = s.number_or("dt", 1e-3);
  o.control_period = s.number_or("control_period", 0.0);
  if (s.has("control_delay")) {
    const double delay = s.number("control_delay");
    if (delay < 0.0 || delay != std::floor(delay) || delay > kMaxControlDelay) {
      throw s.error("control_delay", "must be a whole number of control periods in [0, " +
                                         std::to_string(kMaxControlDelay) +
                                         "]: 1 is the delay of one computation step");
    }
    o.control_delay = static_cast<int>(delay);
  }
  o.divergence_limit = s.number_or("divergence_limit", o.divergence_limit);
  o.max_steps = s.number_or("max_steps", o.max_steps);
  o.max_memory_mb = s.number_or("max_memory_mb", o.max_memory_mb);
  const IntegratorComponent& integrator =
      find_configured(s, "integrator", kDefaultIntegrator, integrators(), "integrator");
  // The integrator reads its own keys (rtol, atol for dopri5) from [simulation].
  std::vector<std::string> reserved = {"t_final",        "dt",
                                       "control_period", "control_delay",
                                       "integrator",     "output_every",
                                       "initial_state",  "divergence_limit",
                                       "max_steps",      "max_memory_mb",
                                       "noise",          "disturbance"};
  o.integrator = integrator.info.name;
  o.integrator_parameters = read_parameters(s, integrator.info, reserved);
  if (s.has("output_every")) {
    const double every = s.number("output_every");
    if (every < 1.0 || every != std::floor(every) || every > 1e9) {
      throw s.error("output_every", "must be a whole number >= 1 (1 logs every step)");
    }
    o.output_every = static_cast<int>(every);
  }
  const auto n = static_cast<Eigen::Index>(info.state_names.size());
  o.x_op = x_op.size() == n ? x_op : Eigen::VectorXd::Zero(n);
  o.u_op =
      op.u.size() == static_cast<Eigen::Index>(info.input_names.size()) ? op.u : Eigen::VectorXd();
  o.x0 = o.x_op;
  const Section x0 = s.table("initial_state");
  if (s.has("initial_state") && !x0.present()) {
    throw s.error("initial_state", "must be a table by state name, e.g. initial_state = { " +
                                       info.state_names.back() + " = 10.0 }");
  }
  for (const std::string& name : x0.keys()) {
    o.x0(state_of(x0, name, name, info)) = x0.number(name);
  }
  o.noise = read_noise(s, info);
  o.disturbance = read_disturbance(s, info);
  try {
    validate(o, static_cast<Eigen::Index>(info.state_names.size()),
             static_cast<Eigen::Index>(info.input_names.size()), commands);
  } catch (const ParameterError& e) {
    throw option_error(s, e);
  } catch (const InvalidArgument& e) {
    throw s.error(e.what());  // The noise or the disturbance.
  }
  // The integrator's values (dopri5: rtol, atol > 0), at their keys, as the run builds it.
  try {
    (void)integrator.build(o.integrator_parameters, n, o.dt);
  } catch (const ParameterError& e) {
    throw located(s, e);
  }
}

void read_metrics(const Section& s, MetricOptions& m) {
  s.allow_only({"reaching_epsilon", "reaching_tolerance", "chatter_cutoff_hz", "switch_band"});
  m.reaching_epsilon = s.number_or("reaching_epsilon", 0.0);
  m.reaching_tolerance = s.number_or("reaching_tolerance", m.reaching_tolerance);
  m.chatter_cutoff_hz = s.number_or("chatter_cutoff_hz", m.chatter_cutoff_hz);
  m.switch_band = s.number_or("switch_band", m.switch_band);
  if (m.reaching_epsilon < 0.0) {
    throw s.error("reaching_epsilon", "must be >= 0 (0: relative, see reaching_tolerance)");
  }
  if (!(m.reaching_tolerance > 0.0 && m.reaching_tolerance < 1.0)) {
    throw s.error("reaching_tolerance", "must lie in (0, 1), e.g. 0.01");
  }
  if (!(m.chatter_cutoff_hz > 0.0)) throw s.error("chatter_cutoff_hz", "must be > 0, e.g. 10");
  if (!(m.switch_band >= 0.0 && m.switch_band < 1.0)) {
    throw s.error("switch_band",
                  "must lie in [0, 1), a fraction of max ||s||, e.g. 1e-9 (0 counts every change "
                  "of sign)");
  }
}

void read_settling(const Section& s, MetricOptions& m, SettleOptions& settle) {
  s.allow_only({"window", "error_band", "rate_band"});
  m.final_window = s.number_or("window", m.final_window);
  settle.error_band = s.number_or("error_band", settle.error_band);
  settle.rate_band = s.number_or("rate_band", settle.rate_band);
  m.settling_band = settle.error_band;  // The settling_time metric's band is the verdict's.
  // The core checks each value once and names the option; it is located here.
  try {
    validate(m);
    validate(settle);
  } catch (const ParameterError& e) {
    throw option_error(s, e);
  }
}

Requirements read_requirements(const Section& s, const Metrics& layout) {
  Requirements r;
  if (!s.present()) return r;
  s.allow_only({"settled", "bounds"});
  r.settled = true;
  if (s.has("settled")) {
    const toml::node& flag = s.node("settled");
    if (!flag.is_boolean()) throw s.error("settled", "must be true or false");
    r.settled = flag.as_boolean()->get();
  }
  if (s.has("bounds")) {
    for (const std::string& text : s.strings("bounds")) {
      try {
        MetricBound bound = parse_bound(text);
        (void)metric_value(layout, bound.path);  // A path this run will have.
        r.bounds.push_back(std::move(bound));
      } catch (const InvalidArgument& e) {
        throw s.error("bounds", e.what());
      }
    }
  }
  return r;
}

}  // namespace smc::compose
