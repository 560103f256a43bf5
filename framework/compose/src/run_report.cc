#include <smc/compose/run_report.h>

#include <smc/base/format.h>
#include <smc/core/metric_paths.h>

#include <smc/compose/json_values.h>

namespace smc::compose {

namespace {

std::string outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kCompleted:
      return "completed";
    case Outcome::kDiverged:
      return "diverged";
    case Outcome::kPlantError:
      return "plant_error";
  }
  return "unknown";
}

}  // namespace

nlohmann::json metrics_json(const Metrics& m) {
  // The groups exist even when empty (no tracked output, say); the values come from the one
  // list of metric paths.
  const nlohmann::json empty = nlohmann::json::object();
  nlohmann::json j = {
      {"max_abs_error", empty},   {"tracking", empty},
      {"state_deviation", empty}, {"saturation_fraction", empty},
      {"effort", empty},          {"chatter", {{"inputs", empty}, {"sliding", empty}}}};
  visit_metrics(m, [&](const std::vector<std::string>& path, std::optional<double> value) {
    nlohmann::json* node = &j;
    for (const std::string& segment : path) node = &(*node)[segment];
    *node = value ? nlohmann::json(*value) : nlohmann::json();
  });
  return j;
}

nlohmann::json summary_json(const SimulationJob& job, const SimulationResult& result) {
  nlohmann::json j;
  j["stable"] = result.stable();
  j["outcome"] = outcome_name(result.outcome);
  j["t_end"] = result.t_end;
  j["message"] = result.message.empty() ? nlohmann::json() : nlohmann::json(result.message);
  const nlohmann::json metrics = metrics_json(result.metrics);
  for (const char* key : {"max_abs_error", "reaching_time", "chatter", "saturation_fraction"}) {
    j[key] = metrics[key];
  }
  j["metrics"] = metrics;
  const PlantInfo& info = job.plant.info;
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [name, value] : job.plant.plant->parameter_values().values()) {
    params[name] = parameter_json(value);
  }
  j["plant"] = {
      {"name", info.name},          {"version", info.version},    {"path", job.plant.path.string()},
      {"states", info.state_names}, {"inputs", info.input_names}, {"parameters", params}};
  nlohmann::json controller = {{"kind", job.controller_kind},
                               {"description", job.make_controller()->describe()}};
  if (job.design) {
    const Design& d = job.design->design;
    controller["reaching_law"] = d.reaching_law;
    controller["smoothing"] = {{"kind", job.design->problem.smoothing.name},
                               {"delta", job.design->delta}};
    controller["L"] = matrix_json(d.L);
    controller["G"] = matrix_json(d.surface.G);
    for (const LawMatrix& term : d.law.matrices) {
      if (term.in_report) controller[term.name] = matrix_json(term.value);
    }
    for (const auto& [name, value] : d.law.scalars) {
      if (name == "rho") controller[name] = value;
    }
    if (d.feedforward) controller["F"] = matrix_json(d.feedforward->F);
  } else {
    controller["smoothing"] = {{"kind", job.fixed_smoothing}, {"delta", job.fixed_delta}};
    controller["L"] = matrix_json(job.fixed.L);
    controller["M"] = matrix_json(job.fixed.M);
    controller["N"] = matrix_json(job.fixed.N);
    controller["F"] = matrix_json(job.fixed.F);
    controller["rho"] = job.fixed.rho;
  }
  j["controller"] = controller;
  j["reference"] = job.reference;
  j["config_source"] = job.config_source;
  j["config"] = job.config;
  return j;
}

void print_run(std::ostream& out, const SimulationJob& job, const SimulationResult& result) {
  const Metrics& m = result.metrics;
  const auto num = [](double v) { return format_number(v); };
  out << (job.title.empty() ? job.config_source : job.title) << "\n"
      << "  plant        " << job.plant.info.name << " (" << job.plant.path.string() << ")\n"
      << "  controller   " << job.controller_kind << ": " << job.make_controller()->describe()
      << "\n"
      << "  outcome      "
      << (result.stable() ? "completed, stable" : "UNSTABLE: " + result.message) << "\n"
      << "  simulated    " << num(m.duration) << " s\n";
  for (const ErrorMetrics& e : m.tracking) {
    out << "  tracking " << e.name << "   max |e| " << num(e.max_abs) << ", IAE " << num(e.iae)
        << ", ISE " << num(e.ise) << "\n";
  }
  out << "  reaching     "
      << (m.reaching_time ? "t = " + num(*m.reaching_time) + " s" : std::string("not reached"))
      << " (|s| <= " << num(m.reaching_epsilon) << " from then on)\n";
  out << "  states       max |x|:";
  for (const ErrorMetrics& e : m.states) out << " " << e.name << " " << num(e.max_abs);
  out << "\n";
  for (const InputMetrics& in : m.inputs) {
    out << "  input " << in.name << "   saturated " << num(100.0 * in.saturation_fraction)
        << "% of the time, rms " << num(in.effort_rms) << ", total variation "
        << num(in.total_variation_rate) << "/s, power above " << num(m.chatter_cutoff_hz) << " Hz "
        << num(100.0 * in.high_frequency_fraction) << "%\n";
  }
  for (const SlidingMetrics& s : m.sliding) {
    out << "  " << s.name << "           sign switches " << num(s.sign_switch_rate)
        << "/s, max |s| " << num(s.max_abs) << "\n";
  }
}

}  // namespace smc::compose
