#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/design.h>
#include <smc/core/unit_vector_law.h>
#include <smc/linalg/c2d.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/schur.h>
#include <Eigen/LU>
#include <algorithm>

namespace smc {

namespace {

// Runs one step of the design: a DesignError that has no stage yet (from a linear-algebra
// routine) is passed on with the step's.
template <class Step>
auto at_stage(DesignError::Stage stage, Step&& step) {
  try {
    return step();
  } catch (const DesignError& e) {
    if (e.stage() != DesignError::Stage::kNone) throw;
    throw DesignError(stage, e.what());
  }
}

}  // namespace

namespace {

using Stage = DesignError::Stage;

// x_op (n) and u_op (m) in full: empty vectors are the origin.
OperatingPoint full_operating_point(const LinearModel& model, const OperatingPoint& op) {
  const Eigen::Index n = model.num_states(), m = model.num_inputs();
  OperatingPoint out;
  out.x = op.x.size() == 0 ? Eigen::VectorXd::Zero(n) : op.x;
  out.u = op.u.size() == 0 ? Eigen::VectorXd::Zero(m) : op.u;
  if (out.x.size() != n || out.u.size() != m || !out.x.allFinite() || !out.u.allFinite()) {
    throw InvalidArgument("design: the operating point must have " + std::to_string(n) +
                          " finite states and " + std::to_string(m) + " finite inputs");
  }
  return out;
}

Feedforward feedforward_of(const LinearModel& model, const Eigen::MatrixXd& H,
                           const Eigen::MatrixXd& L) {
  return at_stage(Stage::kFeedforward, [&] {
    try {
      return command_generator_feedforward(model.A, model.B, H, L);
    } catch (const InvalidArgument& e) {
      // Sizes and entries come from the steps above: a failure of this step all the same.
      throw DesignError(Stage::kFeedforward,
                        std::string("the feedforward of the tracked outputs fails: ") + e.what());
    }
  });
}

// The surface designed on the regular form of the ZOH model at period T, re-expressed on the
// continuous regular form `rf`: with G Tᵀ = [M1 M2], K = M2⁻¹ M1 is the same surface (rows
// scaled by M2⁻¹; M2 B2 = G_d B, so M2 is invertible where the sampled law can act).
Surface discrete_surface(const LinearModel& model, const SurfaceDesigner& designer,
                         const linalg::RegularForm& rf, double T) {
  const linalg::SampledModel sampled = linalg::c2d(model.A, model.B, T);
  const linalg::RegularForm rf_d = linalg::regular_form(sampled.Phi, sampled.Gamma);
  const Surface sd = designer.design_discrete(rf_d, T);
  const Eigen::Index m = rf.m(), r = rf.n() - m;
  const Eigen::MatrixXd M = sd.G * rf.T.transpose();
  const Eigen::PartialPivLU<Eigen::MatrixXd> M2(M.rightCols(m));
  if (!(std::abs(M2.determinant()) > 0.0) || !M2.solve(M.leftCols(r)).allFinite()) {
    throw DesignError(
        "the surface designed on the sampled model has G B singular: the "
        "continuous input cannot act on it; lengthen or shorten the period");
  }
  Surface s = make_surface(sd.designer, rf, M2.solve(M.leftCols(r)));
  s.diagnostics = sd.diagnostics;
  s.notes = sd.notes;
  s.riccati_P = sd.riccati_P;
  s.sample_period = T;
  s.discrete_poles = sd.sliding_poles;
  std::sort(s.discrete_poles.begin(), s.discrete_poles.end(),
            [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  s.notes.push_back("designed on the sampled model at T = " + format_number(T) +
                    ": sampled sliding poles z = " + format_complex_list(s.discrete_poles));
  return s;
}

// Regular form → surface → the law's terms → L, on `model` about the full point `op`.
Design surface_and_law(const LinearModel& model, const SurfaceDesigner& designer,
                       const ReachingLaw& law, const OperatingPoint& op,
                       const std::optional<UncertaintyBounds>& uncertainty, double surface_period) {
  const Eigen::MatrixXd& Phi = law.Phi();
  Design d;
  d.model = model;
  d.operating_point = op;
  d.regular_form = linalg::regular_form(model.A, model.B);
  d.surface = at_stage(Stage::kSurface, [&] {
    return surface_period > 0.0 ? discrete_surface(model, designer, d.regular_form, surface_period)
                                : designer.design(d.regular_form);
  });
  d.reaching_law = law.name();
  d.Phi = Phi;
  d.law = at_stage(Stage::kLaw, [&] {
    return law.design(LawDesignContext{model, d.regular_form, d.surface, uncertainty});
  });
  const Eigen::MatrixXd GB = d.surface.G * model.B;
  d.L = d.law.L
            ? *d.law.L
            : Eigen::MatrixXd(GB.partialPivLu().solve(Phi * d.surface.G - d.surface.G * model.A));
  d.G_unit = GB.partialPivLu().solve(d.surface.G);
  const Eigen::MatrixXd closed = model.A + model.B * d.L;
  d.closed_loop_poles = linalg::sorted_by_real_part(linalg::eigenvalues(closed));
  d.identity_residual = reaching_identity_residual(model.A, model.B, d.surface.G, d.L, Phi);
  return d;
}

// The design on [x_r; x], and the feedforward that rests the integrals at zero: F = Ω22 − L_x
// Ω12 from the plant's own [A B; H 0], x_ss = [0; Ω12].
Design with_integral_action(const LinearModel& model, const SurfaceDesigner& designer,
                            const ReachingLaw& law, const DesignOptions& options,
                            const OperatingPoint& op) {
  if (options.tracked_outputs.empty()) {
    throw DesignError(Stage::kFeedforward,
                      "integral action integrates the error of the tracked outputs; name them "
                      "(tracked outputs, [reference] output)");
  }
  const Eigen::MatrixXd H = output_matrix(model, options.tracked_outputs);
  if (const std::string refusal = integral_action_refusal(model, H); !refusal.empty()) {
    throw DesignError(Stage::kFeedforward, "integral action: " + refusal);
  }
  const Eigen::Index p = H.rows(), n = model.num_states();
  const LinearModel augmented = integral_augmented(model, H, options.tracked_outputs);
  OperatingPoint op_a;
  op_a.x = Eigen::VectorXd::Zero(p + n);
  op_a.x.tail(n) = op.x;
  op_a.u = op.u;
  std::optional<UncertaintyBounds> uncertainty;
  if (options.uncertainty) uncertainty = integral_augmented(*options.uncertainty, p);
  Design d = surface_and_law(augmented, designer, law, op_a, uncertainty, options.surface_period);
  Feedforward f = feedforward_of(model, H, d.L.rightCols(n));
  f.H = Eigen::MatrixXd::Zero(p, p + n);
  f.H.rightCols(n) = H;
  const Eigen::MatrixXd x_ss = f.x_ss;
  f.x_ss = Eigen::MatrixXd::Zero(p + n, p);
  f.x_ss.bottomRows(n) = x_ss;
  d.feedforward = std::move(f);
  d.integral = IntegralAction{H, model, options.input_limits};
  return d;
}

}  // namespace

Design design_controller(const LinearModel& model, const SurfaceDesigner& designer,
                         const ReachingLaw& law, const DesignOptions& options) {
  validate(model);
  const Eigen::Index m = model.num_inputs();
  const Eigen::MatrixXd& Phi = law.Phi();
  if (law.size() != m || Phi.rows() != m || Phi.cols() != m || !Phi.allFinite()) {
    throw DesignError(DesignError::Stage::kLaw,
                      "design: the reaching law '" + law.name() + "' has " +
                          std::to_string(law.size()) + " sliding variables and a " +
                          std::to_string(Phi.rows()) + "x" + std::to_string(Phi.cols()) +
                          " linear part; the plant needs a finite " + std::to_string(m) + "x" +
                          std::to_string(m) + " one");
  }
  const OperatingPoint op = full_operating_point(model, options.operating_point);
  Design d;
  if (options.integral) {
    d = with_integral_action(model, designer, law, options, op);
  } else {
    d = surface_and_law(model, designer, law, op, options.uncertainty, options.surface_period);
    if (!options.tracked_outputs.empty()) {
      d.feedforward = feedforward_of(model, output_matrix(model, options.tracked_outputs), d.L);
    }
  }
  d.input_limits = options.input_limits;
  return d;
}

SlidingModeGains sliding_mode_gains(const Design& design) {
  const Eigen::Index n = design.model.num_states();
  const Eigen::Index m = design.model.num_inputs();
  SlidingModeGains g;
  g.L = design.L;
  g.G = design.surface.G;
  g.W = (g.G * design.model.B).inverse();
  g.F = design.feedforward ? design.feedforward->F : Eigen::MatrixXd::Zero(m, 0);
  g.X_ss = design.feedforward ? design.feedforward->x_ss : Eigen::MatrixXd::Zero(n, 0);
  const OperatingPoint& op = design.operating_point;
  const auto nonzero = [](const Eigen::VectorXd& v) { return (v.array() != 0.0).any(); };
  if (op.x.size() == n && nonzero(op.x)) {
    g.x_op = op.x;
    if (design.feedforward) g.r_op = design.feedforward->H * op.x;
  }
  if (op.u.size() == m && nonzero(op.u)) g.u_op = op.u;
  return g;
}

}  // namespace smc
