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
  const Eigen::MatrixXd GB = d.surface.G * model.B;
  if (options.unit_vector) {
    d.law = unit_vector_law(d.regular_form, d.surface.K, options.lambda3_star);
  } else {
    const Eigen::Index m = model.num_inputs();
    if (options.lambda3_star.rows() != m || options.lambda3_star.cols() != m ||
        !options.lambda3_star.allFinite()) {
      throw InvalidArgument("design: the reaching law's linear part must be a finite " +
                            std::to_string(m) + "x" + std::to_string(m) + " matrix");
    }
    d.law.Lambda3_star = options.lambda3_star;
    d.law.L = GB.partialPivLu().solve(options.lambda3_star * d.surface.G - d.surface.G * model.A);
  }
  d.G_unit = GB.partialPivLu().solve(d.surface.G);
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
  if (options.uncertainty && options.unit_vector) {
    d.rho_bound = rho_from_bounds(model.B, d.law.L, *options.uncertainty);
  }
  return d;
}

}  // namespace smc
