#include <smc/base/error.h>
#include <smc/core/design.h>
#include <smc/core/unit_vector_law.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/schur.h>
#include <Eigen/LU>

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
  Design d;
  d.model = model;
  const OperatingPoint& op = options.operating_point;
  d.operating_point.x = op.x.size() == 0 ? Eigen::VectorXd::Zero(model.num_states()) : op.x;
  d.operating_point.u = op.u.size() == 0 ? Eigen::VectorXd::Zero(m) : op.u;
  if (d.operating_point.x.size() != model.num_states() || d.operating_point.u.size() != m ||
      !d.operating_point.x.allFinite() || !d.operating_point.u.allFinite()) {
    throw InvalidArgument("design: the operating point must have " +
                          std::to_string(model.num_states()) + " finite states and " +
                          std::to_string(m) + " finite inputs");
  }
  d.regular_form = linalg::regular_form(model.A, model.B);
  using Stage = DesignError::Stage;
  d.surface = at_stage(Stage::kSurface, [&] { return designer.design(d.regular_form); });
  d.reaching_law = law.name();
  d.Phi = Phi;
  d.law = at_stage(Stage::kLaw, [&] {
    return law.design(LawDesignContext{model, d.regular_form, d.surface, options.uncertainty});
  });
  const Eigen::MatrixXd GB = d.surface.G * model.B;
  d.L = d.law.L
            ? *d.law.L
            : Eigen::MatrixXd(GB.partialPivLu().solve(Phi * d.surface.G - d.surface.G * model.A));
  d.G_unit = GB.partialPivLu().solve(d.surface.G);
  const Eigen::MatrixXd closed = model.A + model.B * d.L;
  d.closed_loop_poles = linalg::sorted_by_real_part(linalg::eigenvalues(closed));
  d.identity_residual = reaching_identity_residual(model.A, model.B, d.surface.G, d.L, Phi);
  if (!options.tracked_outputs.empty()) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(
        static_cast<Eigen::Index>(options.tracked_outputs.size()), model.num_states());
    for (std::size_t i = 0; i < options.tracked_outputs.size(); ++i) {
      H(static_cast<Eigen::Index>(i), state_index(model, options.tracked_outputs[i])) = 1.0;
    }
    d.feedforward = at_stage(Stage::kFeedforward, [&] {
      try {
        return command_generator_feedforward(model.A, model.B, H, d.L);
      } catch (const InvalidArgument& e) {
        // Sizes and entries come from the steps above: a failure of this step all the same.
        throw DesignError(Stage::kFeedforward,
                          std::string("the feedforward of the tracked outputs fails: ") + e.what());
      }
    });
  }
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
