#include "compose/run_options.h"

#include <smc/error.h>
#include <smc/format.h>
#include <smc/nearest.h>
#include <cmath>
#include <numbers>

namespace smc::compose {

namespace {

// Runs a factory, turning its InvalidArgument into a ConfigError located at `key`.
template <typename Make>
auto located(const Section& s, const std::string& key, Make make) {
  try {
    return make();
  } catch (const InvalidArgument& e) {
    throw s.error(key, e.what());
  }
}

std::vector<double> numbers(const Section& s, const std::string& key) {
  const Eigen::VectorXd v = s.vector(key);
  return {v.data(), v.data() + v.size()};
}

}  // namespace

Eigen::Index state_of(const Section& s, const std::string& key, const std::string& name,
                      const PlantInfo& info) {
  for (std::size_t i = 0; i < info.state_names.size(); ++i) {
    if (info.state_names[i] == name) return static_cast<Eigen::Index>(i);
  }
  throw s.error(key, "no state named '" + name + "'" + did_you_mean(name, info.state_names) +
                         "; the states are: " + join(info.state_names));
}

std::shared_ptr<const Reference> reference_signal(const Section& r, const std::string& kind) {
  if (kind == "step") {
    r.allow_only({"output", "kind", "value", "start"});
    const double value = r.number("value");
    const double start = r.number_or("start", 0.0);
    return located(r, "start", [&] { return make_step_reference(value, start); });
  }
  if (kind == "ramp_hold") {
    r.allow_only({"output", "kind", "rate", "hold_after"});
    const double rate = r.number("rate");
    const double hold = r.number("hold_after");
    return located(r, "hold_after", [&] { return make_ramp_hold_reference(rate, hold); });
  }
  if (kind == "sine") {
    r.allow_only({"output", "kind", "amplitude", "frequency_hz", "phase_deg", "offset"});
    const double a = r.number("amplitude");
    const double f = r.number("frequency_hz");
    const double phase = r.number_or("phase_deg", 0.0) * std::numbers::pi / 180.0;
    const double offset = r.number_or("offset", 0.0);
    return located(r, "frequency_hz", [&] { return make_sine_reference(a, f, phase, offset); });
  }
  if (kind == "table") {
    r.allow_only({"output", "kind", "times", "values"});
    std::vector<double> times = numbers(r, "times");
    std::vector<double> values = numbers(r, "values");
    return located(r, "times", [&] { return make_table_reference(times, values); });
  }
  const std::vector<std::string> kinds = {"ramp_hold", "sine", "step", "table"};
  throw r.error("kind", "unknown reference kind '" + kind + "'" + did_you_mean(kind, kinds) +
                            "; available: " + join(kinds));
}

void read_simulation(const Section& s, const PlantInfo& info, Eigen::Index commands,
                     SimulationOptions& o) {
  s.allow_only({"t_final", "dt", "control_period", "integrator", "rtol", "atol", "initial_state",
                "output_every", "divergence_limit", "max_steps", "max_memory_mb"});
  o.t_final = s.number_or("t_final", 10.0);
  o.dt = s.number_or("dt", 1e-3);
  o.control_period = s.number_or("control_period", 0.0);
  o.rtol = s.number_or("rtol", o.rtol);
  o.atol = s.number_or("atol", o.atol);
  o.divergence_limit = s.number_or("divergence_limit", o.divergence_limit);
  o.max_steps = s.number_or("max_steps", o.max_steps);
  o.max_memory_mb = s.number_or("max_memory_mb", o.max_memory_mb);
  const std::string integrator = s.string_or("integrator", "rk4");
  if (integrator == "rk4") {
    o.integrator = IntegratorKind::kRk4;
  } else if (integrator == "dopri5") {
    o.integrator = IntegratorKind::kDopri5;
  } else {
    throw s.error("integrator",
                  "must be \"rk4\" (fixed step dt) or \"dopri5\" (adaptive, "
                  "Boost.Odeint), got '" +
                      integrator + "'");
  }
  if (s.has("output_every")) {
    const double every = s.number("output_every");
    if (every < 1.0 || every != std::floor(every) || every > 1e9) {
      throw s.error("output_every", "must be a whole number >= 1 (1 logs every step)");
    }
    o.output_every = static_cast<int>(every);
  }
  o.x0 = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(info.state_names.size()));
  const Section x0 = s.table("initial_state");
  if (s.has("initial_state") && !x0.present()) {
    throw s.error("initial_state", "must be a table by state name, e.g. initial_state = { " +
                                       info.state_names.back() + " = 10.0 }");
  }
  for (const std::string& name : x0.keys()) {
    o.x0(state_of(x0, name, name, info)) = x0.number(name);
  }
  // Report each bad option at its key.
  const auto key_of = [](const std::string& message) {
    for (const char* key : {"control_period", "t_final", "dt", "rtol", "atol", "output_every",
                            "divergence_limit", "max_steps", "max_memory_mb", "initial_state"}) {
      if (message.find(std::string("simulation.") + key) != std::string::npos) return key;
    }
    return "dt";
  };
  try {
    validate(o, static_cast<Eigen::Index>(info.state_names.size()),
             static_cast<Eigen::Index>(info.input_names.size()), commands);
  } catch (const InvalidArgument& e) {
    const std::string key = key_of(e.what());
    std::string message = e.what();
    const std::string prefix = "simulation." + key + " ";
    if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
    throw s.has(key) ? s.error(key, message) : s.error(e.what());
  }
}

void read_metrics(const Section& s, MetricOptions& m) {
  s.allow_only({"reaching_epsilon", "reaching_tolerance", "chatter_cutoff_hz"});
  m.reaching_epsilon = s.number_or("reaching_epsilon", 0.0);
  m.reaching_tolerance = s.number_or("reaching_tolerance", m.reaching_tolerance);
  m.chatter_cutoff_hz = s.number_or("chatter_cutoff_hz", m.chatter_cutoff_hz);
  if (m.reaching_epsilon < 0.0) {
    throw s.error("reaching_epsilon", "must be >= 0 (0: relative, see reaching_tolerance)");
  }
  if (!(m.reaching_tolerance > 0.0 && m.reaching_tolerance < 1.0)) {
    throw s.error("reaching_tolerance", "must lie in (0, 1), e.g. 0.01");
  }
  if (!(m.chatter_cutoff_hz > 0.0)) throw s.error("chatter_cutoff_hz", "must be > 0, e.g. 10");
}

}  // namespace smc::compose
