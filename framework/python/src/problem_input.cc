#include "problem_input.h"

#include <pybind11/stl.h>

#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <smc/core/operating_model.h>
#include <smc/core/reaching_law.h>
#include <smc/core/reference.h>
#include <smc/core/simulation.h>
#include <smc/core/smoothing.h>
#include <smc/designers/designers.h>
#include <algorithm>
#include <cmath>

#include "config_input.h"
#include "convert.h"

namespace smc::python {

namespace {

constexpr const char* kSource = kDictSource;

const std::vector<std::string> kSections = {"title",     "plant",      "surface",    "reaching",
                                            "smoothing", "reference",  "simulation", "metrics",
                                            "settling",  "uncertainty"};

const std::vector<std::string> kSimulationKeys = {
    "t_final",    "dt",           "control_period", "control_delay",
    "integrator", "output_every", "initial_state",  "divergence_limit",
    "max_steps",  "max_memory_mb"};

ConfigError error_at(const std::string& section, const std::string& key,
                     const std::string& message) {
  return ConfigError(std::string(kSource) + ": " + dotted(section, key) + ": " + message);
}

// One section of the dict (absent: an empty one).
struct Table {
  std::string name;
  py::dict dict;

  bool has(const std::string& key) const { return dict.contains(key); }
  py::handle at(const std::string& key) const { return dict[py::str(key)]; }
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& [key, value] : dict) out.push_back(key.cast<std::string>());
    return out;
  }
  void allow_only(const std::vector<std::string>& allowed) const {
    for (const std::string& key : keys()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      throw UnknownKeyError(std::string(kSource) + ": unknown key '" + key + "' in [" + name + "]" +
                            did_you_mean(key, allowed) + "; valid keys: " + join(allowed));
    }
  }
  double number(const std::string& key) const {
    const py::handle v = at(key);
    if (py::isinstance<py::bool_>(v) ||
        !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v))) {
      throw error_at(name, key, "must be a number, got " + describe_python(v));
    }
    return v.cast<double>();
  }
  double number_or(const std::string& key, double fallback) const {
    return has(key) ? number(key) : fallback;
  }
  bool flag_or(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    if (!py::isinstance<py::bool_>(at(key))) {
      throw error_at(name, key, "must be True or False, got " + describe_python(at(key)));
    }
    return at(key).cast<bool>();
  }
  std::string string(const std::string& key) const {
    const py::handle v = at(key);
    if (!py::isinstance<py::str>(v))
      throw error_at(name, key, "must be a string, got " + describe_python(v));
    return v.cast<std::string>();
  }
  std::string string_or(const std::string& key, const std::string& fallback) const {
    return has(key) ? string(key) : fallback;
  }
  Table table(const std::string& key) const {
    if (!has(key)) return {dotted(name, key), py::dict()};
    if (!py::isinstance<py::dict>(at(key))) {
      throw error_at(name, key, "must be a table (a dict), got " + describe_python(at(key)));
    }
    return {dotted(name, key), py::reinterpret_borrow<py::dict>(at(key))};
  }
};

// A value as a configuration file's is bounded: finite, and at most kMaxGain in magnitude.
void check_magnitude(const Table& table, const std::string& key, const ParameterValue& value) {
  const std::string refusal = magnitude_refusal(value);
  if (!refusal.empty()) throw error_at(table.name, key, refusal);
}

// The entry of `family` that `table.key` names (or `fallback`).
template <typename Entry>
const Entry& find_named(const Table& table, const std::string& key, const std::string& fallback,
                        const std::vector<Entry>& family, const std::string& what) {
  const std::string name = table.string_or(key, fallback);
  for (const Entry& e : family) {
    if (e.info.name == name) return e;
  }
  throw error_at(table.name, key, unknown_component_message(what, name, component_names(family)));
}

// The keys of `table` other than `reserved` as the parameters of `info`, kinds checked.
ParameterSet read_parameters(const Table& table, const ComponentInfo& info,
                             const std::vector<std::string>& reserved) {
  std::vector<std::string> allowed = reserved;
  for (const ParameterSpec& spec : info.parameters) allowed.push_back(spec.name);
  table.allow_only(allowed);
  ParameterSet set;
  for (const ParameterSpec& spec : info.parameters) {
    if (!table.has(spec.name)) continue;
    ParameterValue value =
        to_parameter_value(table.at(spec.name), dotted(table.name, spec.name), kSource, spec.kind);
    check_magnitude(table, spec.name, value);
    set.set(spec.name, std::move(value));
  }
  try {
    (void)resolve_component_parameters(info, set);
  } catch (const ParameterKindError& e) {
    throw error_at(table.name, e.parameter(),
                   e.requirement() + ", got " + describe_python(table.at(e.parameter())));
  } catch (const ParameterError& e) {
    throw error_at(table.name, e.parameter(), e.detail());
  }
  return set;
}

// A component built from its parameters alone (a smoothing, signal or integrator).
template <typename Entry>
auto build_checked(const Table& table, const Entry& entry, const ParameterSet& given) {
  try {
    return entry.build(given);
  } catch (const ParameterError& e) {
    throw error_at(table.name, e.parameter(), e.detail());
  }
}

study::Choice read_choice(const Table& table, const std::string& key, const std::string& fallback,
                          const auto& family, const std::string& what,
                          const std::vector<std::string>& reserved) {
  const auto& entry = find_named(table, key, fallback, family, what);
  return {entry.info.name, read_parameters(table, entry.info, reserved)};
}

Eigen::MatrixXd matrix(const Table& table, const std::string& key) {
  const ParameterValue value = to_parameter_value(table.at(key), dotted(table.name, key), kSource);
  check_magnitude(table, key, value);
  if (const auto* m = std::get_if<Eigen::MatrixXd>(&value)) return *m;
  if (const auto* v = std::get_if<Eigen::VectorXd>(&value)) return Eigen::MatrixXd(*v);
  if (const auto* d = std::get_if<double>(&value)) return Eigen::MatrixXd::Constant(1, 1, *d);
  throw error_at(table.name, key,
                 "must be a matrix (a list of rows), got " + describe_python(table.at(key)));
}

void read_uncertainty(const Table& u, study::Problem& problem) {
  u.allow_only({"delta_A", "delta_B", "C", "v_max", "w_max"});
  UncertaintyBounds b;
  if (u.has("delta_A")) b.delta_A = matrix(u, "delta_A");
  if (u.has("delta_B")) b.delta_B = matrix(u, "delta_B");
  if (u.has("C")) b.C = matrix(u, "C");
  b.v_max = u.number_or("v_max", 0.0);
  b.w_max = u.number_or("w_max", 0.0);
  check_magnitude(u, "v_max", b.v_max);
  check_magnitude(u, "w_max", b.w_max);
  if (b.v_max < 0.0) throw error_at(u.name, "v_max", "must be >= 0");
  if (b.w_max < 0.0) throw error_at(u.name, "w_max", "must be >= 0");
  if (b.v_max > 0.0 && !b.C)
    throw error_at(u.name, "v_max", "needs the disturbance input matrix C");
  problem.uncertainty = std::move(b);
}

void read_simulation(const Table& s, DictProblem& out) {
  SimulationOptions& o = out.problem.simulation;
  o.t_final = s.number_or("t_final", 10.0);
  o.dt = s.number_or("dt", 1e-3);
  o.control_period = s.number_or("control_period", 0.0);
  const double delay = s.number_or("control_delay", 0.0);
  if (delay < 0.0 || delay != std::floor(delay) || delay > kMaxControlDelay) {
    throw error_at(s.name, "control_delay",
                   "must be a whole number of control periods in [0, " +
                       std::to_string(kMaxControlDelay) + "]");
  }
  o.control_delay = static_cast<int>(delay);
  o.divergence_limit = s.number_or("divergence_limit", o.divergence_limit);
  o.max_steps = s.number_or("max_steps", o.max_steps);
  o.max_memory_mb = s.number_or("max_memory_mb", o.max_memory_mb);
  const IntegratorComponent& integrator =
      find_named(s, "integrator", kDefaultIntegrator, integrators(), "integrator");
  o.integrator = integrator.info.name;
  o.integrator_parameters = read_parameters(s, integrator.info, kSimulationKeys);
  try {
    (void)integrator.build(o.integrator_parameters, 1, o.dt);  // Its values, at their keys.
  } catch (const ParameterError& e) {
    throw error_at(s.name, e.parameter(), e.detail());
  }
  if (s.has("output_every")) {
    const double every = s.number("output_every");
    if (every < 1.0 || every != std::floor(every) || every > 1e9) {
      throw error_at(s.name, "output_every", "must be a whole number >= 1 (1 logs every step)");
    }
    o.output_every = static_cast<int>(every);
  }
  const Table x0 = s.table("initial_state");
  for (const std::string& name : x0.keys()) out.initial_state.emplace_back(name, x0.number(name));
}

void read_metrics(const Table& s, MetricOptions& m) {
  s.allow_only({"reaching_epsilon", "reaching_tolerance", "chatter_cutoff_hz", "switch_band"});
  m.reaching_epsilon = s.number_or("reaching_epsilon", 0.0);
  m.reaching_tolerance = s.number_or("reaching_tolerance", m.reaching_tolerance);
  m.chatter_cutoff_hz = s.number_or("chatter_cutoff_hz", m.chatter_cutoff_hz);
  m.switch_band = s.number_or("switch_band", m.switch_band);
}

void read_settling(const Table& s, MetricOptions& m, SettleOptions& settle) {
  s.allow_only({"window", "error_band", "rate_band"});
  m.final_window = s.number_or("window", m.final_window);
  settle.error_band = s.number_or("error_band", settle.error_band);
  settle.rate_band = s.number_or("rate_band", settle.rate_band);
  m.settling_band = settle.error_band;
}

}  // namespace

bool direct_route_takes(py::handle dict) {
  if (!py::isinstance<py::dict>(dict)) return false;
  const py::dict d = py::reinterpret_borrow<py::dict>(dict);
  if (!d.contains("plant")) return false;
  const auto only = [](py::handle table, const std::vector<std::string>& keys) {
    if (!py::isinstance<py::dict>(table)) return false;
    for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(table)) {
      if (!py::isinstance<py::str>(key)) return false;
      if (std::find(keys.begin(), keys.end(), key.cast<std::string>()) == keys.end()) {
        return false;
      }
    }
    return true;
  };
  for (const auto& [key, value] : d) {
    if (!py::isinstance<py::str>(key)) return false;
    const std::string name = key.cast<std::string>();
    if (std::find(kSections.begin(), kSections.end(), name) == kSections.end()) return false;
    if (name == "title") {
      if (!py::isinstance<py::str>(value)) return false;
      continue;
    }
    if (!py::isinstance<py::dict>(value)) return false;
    const py::dict table = py::reinterpret_borrow<py::dict>(value);
    if (name == "plant" && !only(table, {"plugin", "params"})) return false;
    if (name == "simulation" && (table.contains("noise") || table.contains("disturbance"))) {
      return false;
    }
    if (name == "uncertainty" && table.contains("from_truth")) return false;
  }
  return true;
}

DictProblem read_dict_problem(py::handle dict) {
  DictProblem out;
  out.config = to_json(dict, "");
  const Table top{"", py::reinterpret_borrow<py::dict>(dict)};
  if (top.has("title")) out.title = top.string("title");

  const Table plant = top.table("plant");
  plant.allow_only({"plugin", "params"});
  if (!plant.has("plugin")) {
    throw ConfigError(std::string(kSource) + ": missing key 'plant.plugin': add it to [plant]");
  }
  out.plugin = plant.string("plugin");
  const Table params = plant.table("params");
  for (const std::string& key : params.keys()) {
    out.plant_params.set(key,
                         to_parameter_value(params.at(key), dotted(params.name, key), kSource));
  }

  study::Problem& p = out.problem;
  const Table surface = top.table("surface");
  p.designer = read_choice(surface, "designer", "lqr", surface_designers(), "designer",
                           {"designer", "integral", "integral_sliding", "domain"});
  p.integral = surface.flag_or("integral", false);
  p.integral_sliding = surface.flag_or("integral_sliding", false);
  const std::string domain = surface.string_or("domain", "continuous");
  if (domain != "continuous" && domain != "discrete") {
    throw error_at("surface", "domain",
                   "must be \"continuous\" or \"discrete\" (designed on the ZOH model at "
                   "simulation.control_period), got '" +
                       domain + "'");
  }
  p.discrete_surface = domain == "discrete";
  const Table reaching = top.table("reaching");
  p.law = read_choice(reaching, "law", "unit_vector", reaching_laws(), "reaching law",
                      {"law", "nonlinear_on", "discretization", "predict_disturbance"});
  const std::string how = reaching.string_or("discretization", "emulated");
  const std::optional<Discretization> discretization = discretization_named(how);
  if (!discretization) {
    throw error_at("reaching", "discretization",
                   std::string("must be ") + kDiscretizationChoices + ", got '" + how + "'");
  }
  p.discretization = *discretization;
  p.predict_disturbance = reaching.flag_or("predict_disturbance", true);
  const std::string on = reaching.string_or("nonlinear_on", "error");
  if (on != "state" && on != "error") {
    throw error_at("reaching", "nonlinear_on",
                   "must be \"state\" (the paper's Eq. 21, on the measured state) or \"error\" "
                   "(on the deviation from the commanded steady state), got '" +
                       on + "'");
  }
  p.nonlinear_on = on == "state" ? NonlinearOn::kState : NonlinearOn::kError;

  const Table smoothing = top.table("smoothing");
  const SmoothingComponent& kind =
      find_named(smoothing, "kind", "unit_vector_delta", smoothings(), "smoothing");
  p.smoothing = {kind.info.name, read_parameters(smoothing, kind.info, {"kind"})};
  out.delta = build_checked(smoothing, kind, p.smoothing.parameters)->width();

  const Table reference = top.table("reference");
  if (top.has("reference")) {
    out.reference = to_json(reference.dict, "reference");
    if (!reference.has("output")) {
      throw ConfigError(std::string(kSource) +
                        ": missing key 'reference.output': add it to [reference]");
    }
    const ParameterValue output =
        to_parameter_value(reference.at("output"), "reference.output", kSource);
    const auto* names = std::get_if<std::vector<std::string>>(&output);
    if (names == nullptr) {
      throw error_at("reference", "output",
                     "must be a state's name (or a list of them), got " +
                         describe_python(reference.at("output")));
    }
    p.tracked_outputs = *names;
    if (reference.has("kind")) {
      const ReferenceComponent& signal =
          find_named(reference, "kind", "", references(), "reference kind");
      p.reference = study::Choice{signal.info.name,
                                  read_parameters(reference, signal.info, {"output", "kind"})};
      (void)build_checked(reference, signal, p.reference->parameters);
    } else {
      reference.allow_only({"output", "kind"});
    }
  }
  if (p.integral && p.tracked_outputs.empty()) {
    throw error_at("surface", "integral",
                   "integrates the error of the tracked outputs: add reference.output (and a "
                   "command signal to fly), or remove integral");
  }
  read_simulation(top.table("simulation"), out);
  read_metrics(top.table("metrics"), p.metrics);
  read_settling(top.table("settling"), p.metrics, p.settle);
  if (top.has("uncertainty")) {
    read_uncertainty(top.table("uncertainty"), p);
    out.has_uncertainty = true;
  }
  return out;
}

}  // namespace smc::python
