#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <smc/core/integral_sliding.h>
#include <smc/core/reaching_law.h>
#include <smc/core/reference.h>
#include <smc/core/sampled_controller.h>
#include <smc/core/smoothing.h>
#include <smc/core/terminal_controller.h>
#include <smc/designers/designers.h>
#include <smc/designers/terminal.h>
#include <smc/linalg/c2d.h>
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

Design design_problem(const Problem& problem, const LinearModel& model, const OperatingPoint& point,
                      const InputLimits& limits) {
  if (problem.integral && is_terminal_designer(problem.designer.name)) {
    throw ParameterError("surface", "integral",
                         "does not combine with the '" + problem.designer.name +
                             "' designer, whose positions are the plant's own states, not the "
                             "integral-augmented plant's: remove integral, or use lqr or "
                             "pole_placement");
  }
  // With integral action the designer's options (Q, poles, ...) are of the augmented model.
  const std::unique_ptr<SurfaceDesigner> designer =
      find_component(surface_designers(), problem.designer.name, "designer")
          .build(problem.designer.parameters,
                 problem.integral && !problem.tracked_outputs.empty()
                     ? integral_augmented(model, problem.tracked_outputs)
                     : model);
  const std::unique_ptr<ReachingLaw> law = build_law(problem, model.num_inputs());
  DesignOptions options;
  options.tracked_outputs = problem.tracked_outputs;
  options.uncertainty = problem.uncertainty;
  options.operating_point = point;
  options.integral = problem.integral;
  options.input_limits = limits;
  if (problem.discrete_surface) options.surface_period = control_period_of(problem.simulation);
  return design_controller(model, *designer, *law, options);
}

std::vector<ScheduledDesign> schedule_points(const Problem& problem, const Plant& plant) {
  std::vector<OperatingModel> trimmed;
  if (problem.schedule) {
    for (const TrimSpec& point : problem.schedule->points) {
      trimmed.push_back(operating_model(plant, point));
    }
  }
  return schedule_points(problem, plant.info().state_names, std::move(trimmed));
}

std::vector<ScheduledDesign> schedule_points(const Problem& problem,
                                             const std::vector<std::string>& states,
                                             std::vector<OperatingModel> trimmed) {
  std::vector<ScheduledDesign> points;
  if (!problem.schedule) return points;
  const ScheduleSpec& spec = *problem.schedule;
  std::string name = spec.state;
  if (spec.on == ScheduleOn::kReference) {
    if (problem.tracked_outputs.empty()) {
      throw InvalidArgument("study: a schedule on the reference needs a tracked output");
    }
    name = problem.tracked_outputs.front();
  }
  if (!position_of(states, name)) {
    throw InvalidArgument("study: schedule: " + no_such_name("state", name, states));
  }
  const auto state = static_cast<Eigen::Index>(index_of("state", name, states));
  for (std::size_t k = 0; k < trimmed.size(); ++k) {
    ScheduledDesign p;
    p.point = std::move(trimmed[k]);
    p.sigma = p.point.point.x(state);
    if (!points.empty() && !(p.sigma > points.back().sigma)) {
      throw InvalidArgument("study: schedule point " + std::to_string(k + 1) + " trims " + name +
                            " to " + format_number(p.sigma) + ", not above point " +
                            std::to_string(k) + "'s " + format_number(points.back().sigma) +
                            ": sort the points by " + name + ", each once");
    }
    points.push_back(std::move(p));
  }
  return points;
}

void design_schedule(const Problem& problem, std::vector<ScheduledDesign>& points,
                     const InputLimits& limits) {
  for (ScheduledDesign& p : points) {
    p.design = design_problem(problem, p.point.model, p.point.point, limits);
    // Signs only matter between neighbours: one point stays the unscheduled design.
    if (points.size() > 1) (void)normalize_surface_signs(p.design);
  }
}

namespace {

// The gain-scheduled controller over the designed points of `schedule`.
std::unique_ptr<Controller> make_scheduled(const Problem& problem, const Design& design,
                                           const std::vector<ScheduledDesign>& schedule) {
  const Eigen::Index m = design.model.num_inputs();
  GainSchedule s;
  if (problem.schedule && problem.schedule->on == ScheduleOn::kReference) {
    s.on = ScheduleOn::kReference;
  } else {
    s.on = ScheduleOn::kState;
    const std::string name = problem.schedule ? problem.schedule->state : std::string();
    s.state = state_index(design.model, name);
  }
  for (const ScheduledDesign& p : schedule) {
    s.sigma.push_back(p.sigma);
    s.gains.push_back(sliding_mode_gains(p.design));
  }
  return make_scheduled_controller(std::move(s), build_law(problem, m), build_smoothing(problem),
                                   problem.nonlinear_on);
}

// A terminal surface's own controller: one model, no integral action or integral sliding.
std::unique_ptr<Controller> make_terminal(const Problem& problem, const Design& design,
                                          const std::vector<ScheduledDesign>& schedule) {
  const std::string name = design.surface.designer;
  const auto refuse = [&](const std::string& what) {
    throw ParameterError("surface", "designer", "'" + name + "' " + what);
  };
  if (!schedule.empty()) {
    refuse("has no gain schedule: remove [schedule], or use lqr or pole_placement");
  }
  // ṡ = (p/q) |v|^(p/q−1) Y (Φ σ + ψ) stalls where v = 0, while the law's integral winds up.
  if (design.surface.terminal->kind == TerminalKind::kNonsingular &&
      problem.law.name == "super_twisting") {
    refuse(
        "does not combine with the super_twisting law: its rate factor |v|^(p/q-1) is zero "
        "where v turns, and the law's integral winds up there (the gap of the maglev swings "
        "+-2 mm for any gains); use the terminal designer, or another law");
  }
  if (problem.integral_sliding) {
    refuse("does not combine with integral_sliding (its surface is not linear); choose one");
  }
  if (problem.nonlinear_on == NonlinearOn::kState) {
    throw ParameterError("reaching", "nonlinear_on",
                         "\"state\" does not apply to the '" + name +
                             "' surface, which acts on the error from the commanded steady "
                             "state: remove nonlinear_on");
  }
  return make_terminal_controller(
      sliding_mode_gains(design), design.model, *design.surface.terminal, design.Phi,
      build_law(problem, design.model.num_inputs()), build_smoothing(problem));
}

// What a sampled law does not combine with, refused at the key that chose it.
void check_sampled(const Problem& problem, const Design& design, const ReachingLaw& law,
                   const std::vector<ScheduledDesign>& schedule) {
  const std::string how = to_string(problem.discretization);
  const auto refuse = [&](const std::string& what) {
    throw ParameterError("reaching", "discretization", "\"" + how + "\" " + what);
  };
  if (problem.discretization == Discretization::kEmulated) {
    throw ParameterError("reaching", "discretization",
                         "\"emulated\" does not apply to the '" + law.name() +
                             "' law, which is defined on the sampled model only: set "
                             "discretization = \"explicit\"");
  }
  if (law.sampled_only() && problem.discretization == Discretization::kImplicit) {
    refuse("does not apply to the '" + law.name() +
           "' law, which places s[k+1] = 0 and has no set-valued part: use \"explicit\"");
  }
  if (problem.discretization == Discretization::kImplicit && !law.has_implicit_step()) {
    refuse("has no form for the '" + law.name() +
           "' law; the implicit laws are constant_rate, exponential, unit_vector and "
           "super_twisting: choose one, or use \"explicit\"");
  }
  if (!schedule.empty()) refuse("has no gain schedule: remove [schedule], or fly it emulated");
  if (design.surface.terminal) {
    refuse("does not combine with the '" + design.surface.designer +
           "' surface, which is not linear: use lqr or pole_placement");
  }
  if (problem.integral_sliding) refuse("does not combine with integral_sliding: choose one");
  if (problem.nonlinear_on == NonlinearOn::kState) {
    throw ParameterError("reaching", "nonlinear_on",
                         "\"state\" does not apply to a law on the sampled model, which acts on "
                         "the error from the commanded steady state: remove nonlinear_on");
  }
  if (problem.discretization == Discretization::kImplicit) {
    const std::unique_ptr<Smoothing> smoothing = build_smoothing(problem);
    if (smoothing->width() > 0.0) {
      throw ParameterError("smoothing", smoothing->name() == "unit_vector_delta" ? "delta" : "kind",
                           "the implicit law solves the sign exactly and has no boundary layer: "
                           "set [smoothing] kind = \"none\" (or delta = 0)");
    }
  }
}

// A law on the sampled nominal model at the control period.
std::unique_ptr<Controller> make_sampled(const Problem& problem, const Design& design,
                                         const std::vector<ScheduledDesign>& schedule) {
  std::unique_ptr<ReachingLaw> law = build_law(problem, design.model.num_inputs());
  check_sampled(problem, design, *law, schedule);
  SampledLawOptions options;
  options.delay = problem.simulation.control_delay;
  options.predict_disturbance = problem.predict_disturbance;
  const InputLimits& limits = design.input_limits;
  const auto m = static_cast<Eigen::Index>(design.model.num_inputs());
  if (static_cast<Eigen::Index>(limits.min.size()) == m &&
      static_cast<Eigen::Index>(limits.max.size()) == m) {
    options.u_min = Eigen::Map<const Eigen::VectorXd>(limits.min.data(), m);
    options.u_max = Eigen::Map<const Eigen::VectorXd>(limits.max.data(), m);
  }
  const linalg::SampledModel sampled =
      linalg::c2d(design.model.A, design.model.B, control_period_of(problem.simulation));
  return make_sampled_controller(sliding_mode_gains(design), sampled, std::move(law),
                                 build_smoothing(problem), problem.discretization, options);
}

}  // namespace

std::unique_ptr<Controller> make_controller(const Problem& problem, const Design& design,
                                            const std::vector<ScheduledDesign>& schedule) {
  const Eigen::Index m = design.model.num_inputs();
  std::unique_ptr<Controller> controller;
  const bool sampled =
      problem.discretization != Discretization::kEmulated || build_law(problem, m)->sampled_only();
  if (sampled && !design.integral) return make_sampled(problem, design, schedule);
  if (sampled) {
    controller = make_sampled(problem, design, schedule);
    return make_integral_action_controller(design.integral->H, std::move(controller),
                                           design.integral->limits,
                                           design.L.leftCols(design.integral->H.rows()));
  }
  if (design.surface.terminal) return make_terminal(problem, design, schedule);
  if (problem.integral_sliding) {
    if (problem.nonlinear_on == NonlinearOn::kState) {
      throw ParameterError("reaching", "nonlinear_on",
                           "\"state\" does not apply to integral sliding mode, whose sigma "
                           "starts at zero wherever the state does: remove nonlinear_on");
    }
    if (!schedule.empty()) {
      throw ParameterError("surface", "integral_sliding",
                           "has no gain schedule: its integral is of one model");
    }
    if (design.integral) {
      // The integrals' own input, the command, is not in the integral of A x + B u0.
      throw ParameterError("surface", "integral_sliding",
                           "does not combine with integral action (the integrals' own input, "
                           "the command, is not in its integral); choose one");
    }
    // σ stays at zero, so only u0 = L x + F r acts: A + B L must be stable by itself, which
    // a law with a singular linear part (Phi) does not give.
    if (!(design.closed_loop_poles.real().maxCoeff() < 0.0)) {
      throw ParameterError(
          "surface", "integral_sliding",
          "flies the linear part u0 = L x alone, and the '" + design.reaching_law +
              "' law leaves A + B L with poles at " +
              format_complex_list(design.closed_loop_poles) +
              " (its Phi is singular); use a law whose Phi is Hurwitz (unit_vector, "
              "exponential, or adaptive_gain with q > 0)");
    }
    controller = make_integral_sliding_controller(sliding_mode_gains(design), design.model,
                                                  build_law(problem, m), build_smoothing(problem));
  } else if (schedule.empty()) {
    controller = make_sliding_mode_controller(sliding_mode_gains(design), build_law(problem, m),
                                              build_smoothing(problem), problem.nonlinear_on);
  } else {
    controller = make_scheduled(problem, design, schedule);
  }
  if (!design.integral) return controller;
  // Which way an integral step pushes each input: the linear part's columns on x_r (at the
  // operating point's design, for a schedule too).
  return make_integral_action_controller(design.integral->H, std::move(controller),
                                         design.integral->limits,
                                         design.L.leftCols(design.integral->H.rows()));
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
  operating_ = operating_model(*plant_.plant, problem_.trim);
  schedule_ = schedule_points(problem_, *plant_.plant);
  check_and_design();
}

PreparedProblem::PreparedProblem(LoadedPlant plant, Problem problem, OperatingModel operating,
                                 std::vector<ScheduledDesign> schedule)
    : plant_(std::move(plant)),
      problem_(std::move(problem)),
      operating_(std::move(operating)),
      schedule_(std::move(schedule)) {
  if (!plant_.plant) throw InvalidArgument("study: the plant was not loaded");
  const std::size_t points = problem_.schedule ? problem_.schedule->points.size() : 0;
  if (schedule_.size() != points) {
    throw InvalidArgument("study: " + std::to_string(schedule_.size()) +
                          " trimmed schedule points for a schedule of " + std::to_string(points));
  }
  check_and_design();
}

void PreparedProblem::check_and_design() {
  problem_.simulation.x_op = operating_.point.x;
  problem_.simulation.u_op = operating_.point.u;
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
  validate(problem_.simulation, model().num_states(), model().num_inputs(),
           problem_.reference ? 1 : 0);
  design_ = design_problem(problem_, model(), operating_.point, limits());
  design_schedule(problem_, schedule_, limits());
  (void)make_controller(problem_, design_, schedule_);
}

Redesign redesign(const PreparedProblem& prepared, const Overrides& overrides) {
  Redesign r{with_overrides(prepared.problem(), overrides), {}, prepared.schedule()};
  r.design =
      design_problem(r.problem, prepared.model(), prepared.operating().point, prepared.limits());
  design_schedule(r.problem, r.schedule, prepared.limits());
  return r;
}

Evaluation evaluate(const PreparedProblem& prepared, const Overrides& overrides, const Plant& plant,
                    Log log) {
  Redesign r = redesign(prepared, overrides);
  const Problem& problem = r.problem;
  Evaluation e;
  e.design = std::move(r.design);
  e.schedule = std::move(r.schedule);
  const std::unique_ptr<Controller> controller = make_controller(problem, e.design, e.schedule);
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
