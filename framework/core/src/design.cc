#include <smc/base/error.h>
#include <smc/core/design.h>
#include <smc/core/unit_vector_law.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/schur.h>
#include <Eigen/LU>

namespace smc {

Design design_controller(const LinearModel& model, const SurfaceDesigner& designer,
                         const ReachingLaw& law, const DesignOptions& options) {
  validate(model);
  const Eigen::Index m = model.num_inputs();
  const Eigen::MatrixXd& Phi = law.Phi();
  if (law.size() != m || Phi.rows() != m || Phi.cols() != m || !Phi.allFinite()) {
    throw InvalidArgument("design: the reaching law '" + law.name() + "' has " +
                          std::to_string(law.size()) + " sliding variables and a " +
                          std::to_string(Phi.rows()) + "x" + std::to_string(Phi.cols()) +
                          " linear part; the plant needs a finite " + std::to_string(m) + "x" +
                          std::to_string(m) + " one");
  }
  Design d;
  d.model = model;
  d.regular_form = linalg::regular_form(model.A, model.B);
  d.surface = designer.design(d.regular_form);
  d.reaching_law = law.name();
  d.Phi = Phi;
  d.law = law.design(LawDesignContext{model, d.regular_form, d.surface, options.uncertainty});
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
    d.feedforward = command_generator_feedforward(model.A, model.B, H, d.L);
  }
  return d;
}

}  // namespace smc
