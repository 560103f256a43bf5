#include "compose/simulate_config.h"

#include <smc/error.h>
#include <smc/feedforward.h>
#include <smc/format.h>
#include <smc/nearest.h>
#include <smc/reference.h>
#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <sstream>

namespace smc::compose {

namespace {

nlohmann::json to_json(const toml::table& table) {
  std::ostringstream out;
  out << toml::json_formatter{table};
  return nlohmann::json::parse(out.str());
}

Eigen::Index state_of(const Section& s, const std::string& key, const std::string& name,
                      const PlantInfo& info) {
  for (std::size_t i = 0; i < info.state_names.size(); ++i) {
    if (info.state_names[i] == name) return static_cast<Eigen::Index>(i);
  }
  throw s.error(key, "no state named '" + name + "'" + did_you_mean(name, info.state_names) +
                         "; the states are: " + join(info.state_names));
}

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

void read_simulation(const Section& s, const PlantInfo& info, SimulationOptions& o) {
  s.allow_only({"t_final", "dt", "control_period", "integrator", "rtol", "atol", "initial_state",
                "output_every", "divergence_limit"});
  o.t_final = s.number_or("t_final", 10.0);
  o.dt = s.number_or("dt", 1e-3);
  o.control_period = s.number_or("control_period", 0.0);
  o.rtol = s.number_or("rtol", o.rtol);
  o.atol = s.number_or("atol", o.atol);
  o.divergence_limit = s.number_or("divergence_limit", o.divergence_limit);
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
    for (const char* key :
         {"control_period", "t_final", "dt", "rtol", "atol", "output_every", "divergence_limit"}) {
      if (message.find(std::string("simulation.") + key) != std::string::npos) return key;
    }
    return "dt";
  };
  try {
    validate(o, static_cast<Eigen::Index>(info.state_names.size()));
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

Eigen::MatrixXd sized(const Section& s, const std::string& key, Eigen::Index rows,
                      Eigen::Index cols) {
  const Eigen::MatrixXd M = s.matrix(key);
  if ((rows >= 0 && M.rows() != rows) || M.cols() != cols) {
    throw s.error(key, "must be " + (rows >= 0 ? std::to_string(rows) : std::string("k")) + "x" +
                           std::to_string(cols) + " (inputs x states), got " +
                           std::to_string(M.rows()) + "x" + std::to_string(M.cols()));
  }
  return M;
}

}  // namespace

SimulationJob prepare_simulation(const Config& config, const PluginSearchPath& path) {
  const Section top = config.top();
  top.allow_only(design_sections());
  SimulationJob job;
  job.config_source = config.source();
  job.config = to_json(config.root());
  if (top.has("title")) job.title = top.string("title");

  const Section controller = top.table("controller");
  job.controller_kind = controller.string_or("kind", "designed");
  if (job.controller_kind != "designed" && job.controller_kind != "fixed") {
    throw controller.error("kind",
                           "must be \"designed\" (the design chain computes the gains) "
                           "or \"fixed\" (fly the given L, M, N, F), got '" +
                               job.controller_kind + "'");
  }
  const Section reaching = top.table("reaching");
  if (job.controller_kind == "designed") {
    controller.allow_only({"kind"});
    job.design = run_design(config, path);
    job.plant = job.design->plant;
  } else {
    controller.allow_only({"kind", "L", "M", "N", "F", "rho", "delta"});
    for (const char* section : {"surface", "uncertainty"}) {
      if (top.has(section)) {
        throw top.error(section, std::string("does not apply to controller.kind = \"fixed\", "
                                             "which flies the given gains; remove [") +
                                     section + "] or use kind = \"designed\"");
      }
    }
    reaching.allow_only({"nonlinear_on"});
    const Section plant = top.table("plant");
    if (!plant.present()) {
      throw ConfigError(config.source() + ": missing [plant]: add [plant] with plugin = \"name\"");
    }
    job.plant = load_configured_plant(config, plant, path);
  }
  const PlantInfo& info = job.plant.info;
  const Eigen::Index n = static_cast<Eigen::Index>(info.state_names.size());
  const Eigen::Index m = static_cast<Eigen::Index>(info.input_names.size());

  // [reference]: one tracked state with its command signal.
  const Section reference = top.table("reference");
  std::shared_ptr<const Reference> signal;
  std::string output;
  if (reference.present()) {
    const std::vector<std::string> outputs = reference.strings("output");
    if (outputs.size() != 1) {
      throw reference.error("output", "a simulation tracks one state: give output = \"name\"");
    }
    output = outputs.front();
    const Eigen::Index state = state_of(reference, "output", output, info);
    if (!reference.has("kind")) {
      throw reference.error("output",
                            "has no command signal: add kind = \"step\", "
                            "\"ramp_hold\", \"sine\" or \"table\" with its keys");
    }
    signal = reference_signal(reference, reference.string("kind"));
    job.references.push_back({state, signal});
    job.reference = to_json(*config.root()["reference"].as_table());
  }
  const Eigen::Index p = static_cast<Eigen::Index>(job.references.size());

  read_simulation(top.table("simulation"), info, job.options);
  read_metrics(top.table("metrics"), job.metrics);

  const NonlinearOn on = nonlinear_on(reaching);
  if (job.design) {
    const DesignJob& d = *job.design;
    SlidingModeGains g;
    g.L = d.design.law.L;
    g.G = d.design.surface.G;
    g.W = (g.G * d.design.model.B).inverse();
    g.F = d.design.feedforward ? d.design.feedforward->F : Eigen::MatrixXd::Zero(m, 0);
    g.X_ss = d.design.feedforward ? d.design.feedforward->x_ss : Eigen::MatrixXd::Zero(n, 0);
    job.make_controller = [g, make_law = d.make_law, make_smoothing = d.make_smoothing, on] {
      return make_sliding_mode_controller(g, make_law(), make_smoothing(), on);
    };
  } else {
    FixedGains& g = job.fixed;
    g.L = sized(controller, "L", m, n);
    g.M = sized(controller, "M", -1, n);
    g.N = sized(controller, "N", m, n);
    g.rho = controller.number("rho");
    if (g.rho < 0.0) throw controller.error("rho", "must be >= 0");
    if (p > 0) {
      g.F = controller.matrix("F");
      if (g.F.rows() != m || g.F.cols() != p) {
        throw controller.error("F", "must be " + std::to_string(m) + "x" + std::to_string(p) +
                                        " (inputs x tracked outputs), got " +
                                        std::to_string(g.F.rows()) + "x" +
                                        std::to_string(g.F.cols()));
      }
    } else {
      if (controller.has("F")) {
        throw controller.error("F",
                               "there is no [reference] to feed forward; remove F or add "
                               "a [reference]");
      }
      g.F = Eigen::MatrixXd::Zero(m, 0);
    }
    const Section smoothing = top.table("smoothing");
    if (smoothing.has("delta")) {
      throw smoothing.error("delta", "in fixed mode the width is controller.delta; remove it");
    }
    smoothing.allow_only({"kind"});
    job.fixed_smoothing = smoothing.string_or("kind", "unit_vector_delta");
    if (smoothing_registry().count(job.fixed_smoothing) == 0) {
      const auto names = names_of(smoothing_registry());
      throw smoothing.error("kind", "unknown smoothing '" + job.fixed_smoothing + "'" +
                                        did_you_mean(job.fixed_smoothing, names) +
                                        "; available: " + join(names));
    }
    const SmoothingEntry& entry = smoothing_registry().at(job.fixed_smoothing);
    job.fixed_delta = entry.takes_width ? controller.number("delta") : 0.0;
    if (!entry.takes_width && controller.has("delta")) {
      throw controller.error("delta", "does not apply to smoothing kind \"none\"; remove it");
    }
    if (job.fixed_delta < 0.0 || (job.fixed_delta == 0.0 && !entry.zero_width_ok)) {
      throw controller.error("delta", "must be >= 0 (> 0 for saturation and tanh)");
    }
    if (on == NonlinearOn::kError && p > 0) {
      const LinearModel model = job.plant.plant->linear_model();
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p, n);
      H(0, job.references.front().state) = 1.0;
      g.X_ss = command_generator_feedforward(model.A, model.B, H, g.L).x_ss;
    }
    job.make_controller = [g, make = entry.make, w = job.fixed_delta, on] {
      return make_fixed_gain_controller(g, make(w), on);
    };
  }
  (void)job.make_controller();  // Every size is checked before the run.
  return job;
}

SimulationResult run_simulation(const SimulationJob& job) {
  const std::unique_ptr<Controller> controller = job.make_controller();
  return simulate(*job.plant.plant, *controller, job.references, job.options, job.metrics);
}

}  // namespace smc::compose
