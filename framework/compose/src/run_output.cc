#include <smc/compose/run_output.h>

#include <smc/base/error.h>
#include <smc/core/metric_paths.h>
#include <unistd.h>
#include <cstdio>
#include <random>
#include <sstream>

#include <smc/compose/atomic_write.h>
#include <smc/compose/plots.h>
#include <smc/compose/report.h>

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

std::string trajectory_csv(const Trajectory& t) {
  std::string out;
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    const std::string& name = t.columns[c];
    if (c) out += ',';
    if (name.find_first_of(",\"") == std::string::npos) {
      out += name;
    } else {  // RFC 4180 quoting.
      out += '"';
      for (char ch : name) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      out += '"';
    }
  }
  out += "\n";
  char buffer[32];
  for (Eigen::Index r = 0; r < t.data.rows(); ++r) {
    for (Eigen::Index c = 0; c < t.data.cols(); ++c) {
      const int n = std::snprintf(buffer, sizeof buffer, "%.17g", t.data(r, c));
      if (c) out += ',';
      out.append(buffer, static_cast<std::size_t>(n));
    }
    out += '\n';
  }
  return out;
}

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
  const auto num = [](double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", v);
    return std::string(buffer);
  };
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

void check_output_dir(const std::filesystem::path& dir, bool force) {
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) return;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw Error("--out '" + dir.string() + "' exists and is not a folder; choose another path");
  }
  if (!std::filesystem::is_empty(dir, ec) && !force) {
    throw Error("--out '" + dir.string() +
                "' is not empty; give --force to replace it, or choose another folder");
  }
}

std::filesystem::path make_stage(const std::filesystem::path& dir) {
  const std::filesystem::path target = std::filesystem::absolute(dir);
  const std::filesystem::path parent = target.parent_path();
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) throw Error("cannot create '" + parent.string() + "': " + ec.message());
  std::random_device random;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::filesystem::path stage =
        parent / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                  std::to_string(random() % 1000000));
    if (std::filesystem::create_directory(stage, ec)) return stage;
  }
  throw Error("cannot create a staging folder in '" + parent.string() + "': " + ec.message());
}

void commit_stage(const std::filesystem::path& stage, const std::filesystem::path& dir) {
  std::error_code ec;
  const std::filesystem::path target = std::filesystem::absolute(dir);
  if (std::filesystem::exists(target, ec)) {
    // Move the old folder aside first so that a failure leaves it intact.
    const std::filesystem::path old = stage.string() + ".old";
    std::filesystem::rename(target, old, ec);
    if (ec) {
      std::filesystem::remove_all(stage, ec);
      throw Error("cannot replace '" + target.string() + "': " + ec.message());
    }
    std::filesystem::rename(stage, target, ec);
    if (ec) {
      std::error_code ignored;
      std::filesystem::rename(old, target, ignored);
      std::filesystem::remove_all(stage, ignored);
      throw Error("cannot move the results into '" + target.string() + "': " + ec.message());
    }
    std::filesystem::remove_all(old, ec);
    return;
  }
  std::filesystem::rename(stage, target, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove_all(stage, ignored);
    throw Error("cannot move the results into '" + target.string() + "': " + ec.message());
  }
}

void write_staged(const std::filesystem::path& dir,
                  const std::function<void(const std::filesystem::path& stage)>& fill) {
  const std::filesystem::path stage = make_stage(dir);
  try {
    fill(stage);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(stage, ec);
    throw;
  }
  commit_stage(stage, dir);
}

std::vector<std::string> write_run(const std::filesystem::path& stage, const SimulationJob& job,
                                   const SimulationResult& result, std::string& plot_note) {
  atomic_write(stage / "trajectory.csv", trajectory_csv(result.trajectory));
  std::vector<std::string> figures;
  if (result.trajectory.data.rows() > 1) {
    const std::string title = job.title.empty() ? job.plant.info.name : job.title;
    figures = render_plots(
        stage, "trajectory.csv",
        plot_layout(result.trajectory, job.plant.info, job.references.size(), title), plot_note);
  } else {
    plot_note = "the run stopped before a second instant was logged: no figures";
  }
  nlohmann::json summary = summary_json(job, result);
  summary["figures"] = figures;
  summary["figures_note"] = plot_note.empty() ? nlohmann::json() : nlohmann::json(plot_note);
  atomic_write(stage / "summary.json", summary.dump(2) + "\n");
  return figures;
}

}  // namespace smc::compose
