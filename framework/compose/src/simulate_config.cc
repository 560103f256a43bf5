#include <smc/compose/simulate_config.h>

#include <smc/core/metric_paths.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <smc/core/feedforward.h>
#include <smc/core/reference.h>
#include <smc/core/smoothing.h>
#include <smc/study/evaluate.h>
#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <sstream>

#include <smc/compose/component_config.h>
#include <smc/compose/operating_config.h>
#include <smc/compose/run_options.h>
#include <smc/output/json_values.h>

namespace smc::compose {

namespace {

Eigen::MatrixXd sized(const Section& s, const std::string& key, Eigen::Index rows,
                      Eigen::Index cols) {
  const Eigen::MatrixXd M = s.matrix(key);
  if ((rows >= 0 && M.rows() != rows) || M.cols() != cols) {
    throw s.error(key, "must be " + (rows >= 0 ? std::to_string(rows) : std::string("k")) + "x" +
                           std::to_string(cols) + " (inputs x states), got " + s.describe(key));
  }
  return M;
}

}  // namespace

SimulationJob prepare_simulation(const Config& config, const PluginSearchPath& path) {
  const Section top = config.top();
  top.allow_only(design_sections());
  SimulationJob job;
  job.config_source = config.source();
  job.config = output::table_json(config.root());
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
    job.truth = job.design->truth;
    job.operating = job.design->operating;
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
    job.truth = load_truth_plant(plant, job.plant);
    const Section trim = plant.table("trim");
    try {
      job.operating =
          configured_operating_model(trim, *job.plant.plant, read_trim(trim, job.plant.info));
    } catch (const InvalidArgument& e) {
      throw plant.error("plugin", e.what());
    }
    if (top.has("schedule")) {
      throw top.error("schedule",
                      "schedules designs; controller.kind = \"fixed\" flies one "
                      "set of gains: remove [schedule] or use kind = \"designed\"");
    }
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
    const study::Choice choice = read_reference(reference);
    signal = find_component(references(), choice.name, "reference kind").build(choice.parameters);
    job.references.push_back({state, signal});
    job.reference = output::table_json(*config.root()["reference"].as_table());
  }
  const Eigen::Index p = static_cast<Eigen::Index>(job.references.size());

  read_simulation(top.table("simulation"), info, p, job.options, job.operating.point.x);
  read_metrics(top.table("metrics"), job.metrics);
  job.metrics.spectral_run = true;  // One run reports every metric; a study turns off what it
                                    // does not read.
  read_settling(top.table("settling"), job.metrics, job.settle);
  std::vector<std::string> tracked;
  for (const TrackedReference& r : job.references) {
    tracked.push_back(info.state_names[static_cast<std::size_t>(r.state)]);
  }
  job.requirements = read_requirements(
      top.table("requirements"), metric_layout(info.state_names, info.input_names, m, tracked));

  const NonlinearOn on = nonlinear_on(reaching);
  if (job.design) {
    const DesignJob& d = *job.design;
    job.make_controller = [problem = d.problem, design = d.design, schedule = d.schedule] {
      return study::make_controller(problem, design, schedule);
    };
  } else {
    FixedGains& g = job.fixed;
    g.L = sized(controller, "L", m, n);
    g.M = sized(controller, "M", -1, n);
    g.N = sized(controller, "N", m, n);
    for (const auto& [key, matrix] :
         {std::pair{"L", &g.L}, std::pair{"M", &g.M}, std::pair{"N", &g.N}}) {
      controller.check_magnitude(key, *matrix);
    }
    g.rho = controller.number("rho");
    controller.check_magnitude("rho", g.rho, 1e300);
    if (g.rho < 0.0) throw controller.error("rho", "must be >= 0");
    if (p > 0) {
      g.F = controller.matrix("F");
      controller.check_magnitude("F", g.F);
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
    // The smoothing's width is controller.delta here: read [smoothing] kind and the width
    // from [controller] as one parameter set.
    const SmoothingComponent& kind =
        find_configured(smoothing, "kind", kDefaultSmoothing, smoothings(), "smoothing");
    (void)read_parameters(smoothing, kind.info, {"kind"});
    job.fixed_smoothing = kind.info.name;
    ParameterSet width;
    if (controller.has("delta")) {
      if (kind.info.parameters.empty()) {
        throw controller.error(
            "delta", "does not apply to smoothing kind \"" + kind.info.name + "\"; remove it");
      }
      width.set("delta", controller.number("delta"));
    }
    try {
      job.fixed_delta = kind.build(width)->width();
    } catch (const ParameterError& e) {
      throw controller.error("delta", e.detail());
    }
    // Fixed gains act on deviations from the operating point, as designed ones do.
    const OperatingPoint& op = job.operating.point;
    if ((op.x.array() != 0.0).any()) {
      g.x_op = op.x;
      if (p > 0) g.r_op = Eigen::VectorXd::Constant(1, op.x(job.references.front().state));
    }
    if ((op.u.array() != 0.0).any()) g.u_op = op.u;
    if (on == NonlinearOn::kError && p > 0) {
      const LinearModel& model = job.operating.model;
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p, n);
      H(0, job.references.front().state) = 1.0;
      g.X_ss = command_generator_feedforward(model.A, model.B, H, g.L).x_ss;
    }
    job.make_controller = [g, kind = &kind, width, on] {
      return make_fixed_gain_controller(g, kind->build(width), on);
    };
  }
  (void)job.make_controller();  // Every size is checked before the run.
  return job;
}

SimulationResult run_simulation(const SimulationJob& job) {
  const std::unique_ptr<Controller> controller = job.make_controller();
  return simulate(*job.truth.plant, *controller, job.references, job.options, job.metrics);
}

SimulationResult run_simulation(const SimulationJob& job,
                                const std::function<void(double)>& on_progress) {
  const std::unique_ptr<Controller> controller = job.make_controller();
  Simulation sim(*job.truth.plant, *controller, job.references, job.options, job.metrics);
  for (long long k = 1; !sim.done(); ++k) {
    sim.step();
    if (k % 4096 == 0) on_progress(sim.progress());
  }
  return sim.finish();
}

Verdict judge(const SimulationJob& job, const SimulationResult& result) {
  return smc::judge(result, job.settle, job.requirements);
}

}  // namespace smc::compose
