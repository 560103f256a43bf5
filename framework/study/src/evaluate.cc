#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <smc/core/reaching_law.h>
#include <smc/core/reference.h>
#include <smc/core/smoothing.h>
#include <smc/designers/designers.h>
#include <smc/study/evaluate.h>
#include <Eigen/LU>
#include <algorithm>

namespace smc::study {

namespace {

std::unique_ptr<ReachingLaw> build_law(const Problem& p, Eigen::Index m) {
  return find_component(reaching_laws(), p.law.name, "reaching law").build(p.law.parameters, m);
}

std::unique_ptr<Smoothing> build_smoothing(const Problem& p) {
  return find_component(smoothings(), p.smoothing.name, "smoothing").build(p.smoothing.parameters);
}

}  // namespace

Design design_problem(const Problem& problem, const LinearModel& model) {
  const std::unique_ptr<SurfaceDesigner> designer =
      find_component(surface_designers(), problem.designer.name, "designer")
          .build(problem.designer.parameters, model);
  const std::unique_ptr<ReachingLaw> law = build_law(problem, model.num_inputs());
  DesignOptions options;
  options.tracked_outputs = problem.tracked_outputs;
  options.uncertainty = problem.uncertainty;
  return design_controller(model, *designer, *law, options);
}

std::unique_ptr<Controller> make_controller(const Problem& problem, const Design& design) {
  const Eigen::Index n = design.model.num_states();
  const Eigen::Index m = design.model.num_inputs();
  SlidingModeGains g;
  g.L = design.L;
  g.G = design.surface.G;
  g.W = (g.G * design.model.B).inverse();
  g.F = design.feedforward ? design.feedforward->F : Eigen::MatrixXd::Zero(m, 0);
  g.X_ss = design.feedforward ? design.feedforward->x_ss : Eigen::MatrixXd::Zero(n, 0);
  return make_sliding_mode_controller(std::move(g), build_law(problem, m), build_smoothing(problem),
                                      problem.nonlinear_on);
}

std::vector<TrackedReference> make_references(const Problem& problem, Eigen::Index state) {
  if (!problem.reference) return {};
  std::shared_ptr<const Reference> signal =
      find_component(references(), problem.reference->name, "reference signal")
          .build(problem.reference->parameters);
  return {TrackedReference{state, std::move(signal)}};
}

PreparedProblem::PreparedProblem(LoadedPlant plant, Problem problem)
    : plant_(std::move(plant)), problem_(std::move(problem)) {
  if (!plant_.plant) throw InvalidArgument("study: the plant was not loaded");
  model_ = plant_.plant->linear_model();
  const std::vector<std::string>& states = plant_.info.state_names;
  for (const std::string& name : problem_.tracked_outputs) {
    if (!position_of(states, name)) {
      throw InvalidArgument("study: tracked output: " + no_such_name("state", name, states));
    }
  }
  if (problem_.reference) {
    if (problem_.tracked_outputs.size() != 1) {
      throw InvalidArgument(
          "study: a reference signal drives one tracked output; give "
          "exactly one in tracked_outputs");
    }
    reference_state_ =
        static_cast<Eigen::Index>(index_of("state", problem_.tracked_outputs.front(), states));
  }
  // Every component and option is checked once, here.
  (void)build_smoothing(problem_);
  (void)make_references(problem_, reference_state_);
  validate(problem_.simulation, model_.num_states(), model_.num_inputs(),
           problem_.reference ? 1 : 0);
  const Design design = design_problem(problem_, model_);
  (void)make_controller(problem_, design);
}

Evaluation evaluate(const PreparedProblem& prepared, const Overrides& overrides, const Plant& plant,
                    Log log) {
  const Problem problem = with_overrides(prepared.problem(), overrides);
  Evaluation e;
  e.design = design_problem(problem, prepared.model());
  const std::unique_ptr<Controller> controller = make_controller(problem, e.design);
  SimulationOptions options = problem.simulation;
  options.log_trajectory = log == Log::kTrajectory;
  e.result = simulate(plant, *controller, make_references(problem, prepared.reference_state()),
                      options, problem.metrics);
  return e;
}

Evaluation evaluate(const PreparedProblem& prepared, const Overrides& overrides, Log log) {
  return evaluate(prepared, overrides, *prepared.plant().plant, log);
}

}  // namespace smc::study
