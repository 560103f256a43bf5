// smc.design() and smc.simulate(): a configuration designed, or designed and flown, with the
// results as NumPy arrays and the dicts of design.json and summary.json.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include "bindings.h"
#include "config_input.h"
#include "convert.h"
#include "problem_input.h"

#include <smc/study/evaluate.h>

#include <smc/compose/design_config.h>
#include <smc/compose/simulate_config.h>
#include <smc/output/output_dir.h>
#include <smc/report/design_report.h>
#include <smc/report/run_files.h>
#include <smc/report/run_report.h>

namespace smc::python {

namespace {

py::dict named(const std::vector<std::pair<std::string, double>>& values) {
  py::dict d;
  for (const auto& [name, value] : values) d[py::str(name)] = value;
  return d;
}

py::dict design_dict(const compose::DesignJob& job) {
  const Design& d = job.design;
  py::dict out;
  out["json"] = to_python(report::design_json(job));
  out["A"] = d.model.A;
  out["B"] = d.model.B;
  out["states"] = d.model.state_names;
  out["inputs"] = d.model.input_names;
  const linalg::RegularForm& rf = d.regular_form;
  out["regular_form"] =
      py::dict(py::arg("T") = rf.T, py::arg("A11") = rf.A11, py::arg("A12") = rf.A12,
               py::arg("A21") = rf.A21, py::arg("A22") = rf.A22, py::arg("B2") = rf.B2);
  out["designer"] = d.surface.designer;
  out["K"] = d.surface.K;
  out["G"] = d.surface.G;
  out["sliding_poles"] = d.surface.sliding_poles;
  out["riccati_P"] = d.surface.riccati_P;
  out["surface_diagnostics"] = named(d.surface.diagnostics);
  out["reaching_law"] = d.reaching_law;
  out["Phi"] = d.Phi;
  out["L"] = d.L;
  out["G_unit"] = d.G_unit;
  out["closed_loop_poles"] = d.closed_loop_poles;
  out["identity_residual"] = d.identity_residual;
  py::dict matrices;
  for (const LawMatrix& matrix : d.law.matrices) matrices[py::str(matrix.name)] = matrix.value;
  out["law"] = py::dict(py::arg("formula") = d.law.formula, py::arg("matrices") = matrices,
                        py::arg("scalars") = named(d.law.scalars));
  if (d.feedforward) {
    const Feedforward& f = *d.feedforward;
    out["feedforward"] = py::dict(py::arg("F") = f.F, py::arg("H") = f.H, py::arg("x_ss") = f.x_ss,
                                  py::arg("u_ss") = f.u_ss, py::arg("square") = f.square,
                                  py::arg("residual") = f.residual);
  } else {
    out["feedforward"] = py::none();
  }
  out["x_op"] = d.operating_point.x;
  out["u_op"] = d.operating_point.u;
  out["smoothing"] = job.problem.smoothing.name;
  out["delta"] = job.delta;
  return out;
}

struct Flight {
  compose::SimulationJob job;
  SimulationResult result;
  nlohmann::json summary;
  std::vector<std::string> figures;
  std::string plot_note;
};

bool direct(const std::string& kind, py::handle payload, py::handle overrides) {
  const bool no_overrides = overrides.is_none() || py::len(overrides) == 0;
  return kind == "dict" && no_overrides && direct_route_takes(payload);
}

// The design of a dict as compose would report it (design.json), from the study API.
compose::DesignJob design_job(const DictProblem& input, const study::PreparedProblem& prepared) {
  compose::DesignJob job;
  job.prepared = std::make_shared<const study::PreparedProblem>(prepared);
  job.config_source = "<dict>";
  job.plant = prepared.plant();
  job.truth = {prepared.plant().plant, {}};
  job.problem = prepared.problem();
  job.delta = input.delta;
  job.design = prepared.design();
  job.schedule = prepared.schedule();
  job.operating = prepared.operating();
  if (input.has_uncertainty) job.uncertainty_origin = "declared delta_A/delta_B";
  job.config = input.config;
  return job;
}

// The flight of a dict as compose would report it (summary.json), from the study API.
compose::SimulationJob simulation_job(const DictProblem& input,
                                      const study::PreparedProblem& prepared,
                                      compose::DesignJob design) {
  compose::SimulationJob job;
  job.config_source = "<dict>";
  job.title = input.title;
  job.plant = prepared.plant();
  job.truth = {prepared.plant().plant, {}};
  job.operating = prepared.operating();
  job.controller_kind = "designed";
  job.make_controller = [problem = prepared.problem(), d = design.design] {
    return study::make_controller(problem, d);
  };
  job.design = std::move(design);
  job.references = study::make_references(prepared.problem(), prepared.reference_state());
  job.reference = input.reference;
  job.options = prepared.problem().simulation;
  job.metrics = prepared.problem().metrics;
  job.settle = prepared.problem().settle;
  job.requirements = prepared.problem().requirements;
  job.config = input.config;
  return job;
}

}  // namespace

py::dict simulation_dict(const compose::SimulationJob& job, const SimulationResult& result,
                         const nlohmann::json& summary) {
  py::dict out;
  out["summary"] = to_python(summary);
  out["columns"] = result.trajectory.columns;
  // Rows × columns, copied once into an array Python owns.
  out["data"] = py::array_t<double>({result.trajectory.data.rows(), result.trajectory.data.cols()},
                                    result.trajectory.data.data());
  out["design"] = job.design ? py::object(design_dict(*job.design)) : py::none();
  return out;
}

void bind_studies(py::module_& m) {
  m.def(
      "_design",
      [](const std::string& kind, py::handle payload, py::handle overrides) {
        if (direct(kind, payload, overrides)) {
          const DictProblem input = read_dict_problem(payload);
          std::optional<compose::DesignJob> job;
          {
            py::gil_scoped_release unlocked;
            // Preparing designs the problem at its own values, its errors located.
            job = design_job(input, prepare_dict_problem(input, false));
          }
          return design_dict(*job);
        }
        const compose::Config config = read_config(kind, payload, overrides);
        std::optional<compose::DesignJob> job;
        {
          py::gil_scoped_release unlocked;
          job = compose::run_design(config, search_path());
        }
        return design_dict(*job);
      },
      py::arg("kind"), py::arg("payload"), py::arg("overrides"));

  m.def(
      "_takes_directly", [](py::handle payload) { return direct_route_takes(payload); },
      py::arg("payload"),
      "Whether a configuration dict is read straight into a study Problem (no compose).");

  m.def(
      "_simulate",
      [](const std::string& kind, py::handle payload, py::handle overrides, const std::string& out,
         bool force, bool degrees, bool keep_trajectory) {
        std::optional<compose::Config> config;
        std::optional<DictProblem> input;
        if (direct(kind, payload, overrides)) {
          input = read_dict_problem(payload);
        } else {
          config = read_config(kind, payload, overrides);
        }
        std::optional<Flight> flight;
        {
          py::gil_scoped_release unlocked;
          compose::SimulationJob job;
          SimulationResult result;
          const bool log = keep_trajectory || !out.empty();
          if (input) {
            // The direct route: the study API designs and flies the problem of the dict.
            const study::PreparedProblem prepared = prepare_dict_problem(*input, true);
            if (!out.empty()) output::check_output_dir(out, force);
            study::Evaluation evaluation;
            locate_study_errors(prepared.problem(), [&] {
              evaluation = study::evaluate(
                  prepared, {}, log ? study::Log::kTrajectory : study::Log::kMetricsOnly);
            });
            job = simulation_job(*input, prepared, design_job(*input, prepared));
            job.options.log_trajectory = log;
            result = std::move(evaluation.result);
          } else {
            job = compose::prepare_simulation(*config, search_path());
            if (!log) job.options.log_trajectory = false;
            if (!out.empty()) output::check_output_dir(out, force);
            result = compose::run_simulation(job);
          }
          nlohmann::json summary = report::summary_json(job, result);
          flight = Flight{std::move(job), std::move(result), std::move(summary), {}, {}};
          if (!out.empty()) {
            output::write_staged(out, [&](const std::filesystem::path& stage) {
              flight->figures =
                  report::write_run(stage, flight->job, flight->result, flight->plot_note, degrees);
            });
          }
        }
        py::dict result = simulation_dict(flight->job, flight->result, flight->summary);
        result["figures"] = flight->figures;
        result["plot_note"] = flight->plot_note;
        return result;
      },
      py::arg("kind"), py::arg("payload"), py::arg("overrides"), py::arg("out"), py::arg("force"),
      py::arg("degrees"), py::arg("keep_trajectory"));
}

}  // namespace smc::python
