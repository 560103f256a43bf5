#include <smc/design.h>
#include <smc/error.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/schur.h>
#include <Eigen/LU>

namespace smc {

Design design_controller(const LinearModel& model, const SurfaceDesigner& designer,
                         const DesignOptions& options) {
  validate(model);
  Design d;
  d.model = model;
  d.regular_form = linalg::regular_form(model.A, model.B);
  d.surface = designer.design(d.regular_form);
  d.law = unit_vector_law(d.regular_form, d.surface.K, options.lambda3_star);
  d.G_unit = (d.surface.G * model.B).partialPivLu().solve(d.surface.G);
  const Eigen::MatrixXd closed = model.A + model.B * d.law.L;
  d.closed_loop_poles = linalg::sorted_by_real_part(linalg::eigenvalues(closed));
  d.identity_residual =
      reaching_identity_residual(model.A, model.B, d.surface.G, d.law.L, options.lambda3_star);
  if (!options.tracked_outputs.empty()) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(
        static_cast<Eigen::Index>(options.tracked_outputs.size()), model.num_states());
    for (std::size_t i = 0; i < options.tracked_outputs.size(); ++i) {
      H(static_cast<Eigen::Index>(i), state_index(model, options.tracked_outputs[i])) = 1.0;
    }
    d.feedforward = command_generator_feedforward(model.A, model.B, H, d.law.L);
  }
  if (options.uncertainty) {
    d.rho_bound = rho_from_bounds(model.B, d.law.L, *options.uncertainty);
  }
  return d;
}

}  // namespace smc
