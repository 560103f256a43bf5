// Which controller flies a design: the sliding-mode controller, a schedule, a terminal
// surface's, integral sliding, a law on the sampled model, each wrapped by integral action
// when the design has it, and the refusals of what does not combine.

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/integral_sliding.h>
#include <smc/core/sampled_controller.h>
#include <smc/core/terminal_controller.h>
#include <smc/linalg/c2d.h>
#include <smc/study/evaluate.h>

#include "problem_components.h"

namespace smc::study {

using detail::build_law;
using detail::build_smoothing;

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

}  // namespace smc::study
