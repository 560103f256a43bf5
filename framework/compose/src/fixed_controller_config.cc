#include <smc/compose/fixed_controller_config.h>

#include <smc/base/error.h>
#include <smc/core/feedforward.h>
#include <smc/core/smoothing.h>

#include <smc/compose/component_config.h>

namespace smc::compose {

namespace {

Eigen::MatrixXd sized_gain(const Section& s, const std::string& key, Eigen::Index rows,
                           Eigen::Index cols) {
  const Eigen::MatrixXd M = s.matrix(key);
  if ((rows >= 0 && M.rows() != rows) || M.cols() != cols) {
    throw s.error(key, "must be " + (rows >= 0 ? std::to_string(rows) : std::string("k")) + "x" +
                           std::to_string(cols) + " (inputs x states), got " + s.describe(key));
  }
  return M;
}

// L, M, N and rho, then F for `p` tracked outputs.
void read_gains(const Section& controller, Eigen::Index n, Eigen::Index m, Eigen::Index p,
                FixedGains& g) {
  g.L = sized_gain(controller, "L", m, n);
  g.M = sized_gain(controller, "M", -1, n);
  g.N = sized_gain(controller, "N", m, n);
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
}

// The smoothing's width is controller.delta here: [smoothing] kind and the width from
// [controller] are read as one parameter set, checked by building the smoothing once.
const SmoothingComponent& read_fixed_smoothing(const Section& controller, const Section& smoothing,
                                               ParameterSet& width, FixedController& out) {
  if (smoothing.has("delta")) {
    throw smoothing.error("delta", "in fixed mode the width is controller.delta; remove it");
  }
  const SmoothingComponent& kind =
      find_configured(smoothing, "kind", kDefaultSmoothing, smoothings(), "smoothing");
  (void)read_parameters(smoothing, kind.info, {"kind"});
  out.smoothing = kind.info.name;
  if (controller.has("delta")) {
    if (kind.info.parameters.empty()) {
      throw controller.error(
          "delta", "does not apply to smoothing kind \"" + kind.info.name + "\"; remove it");
    }
    width.set("delta", controller.number("delta"));
  }
  try {
    out.delta = kind.build(width)->width();
  } catch (const ParameterError& e) {
    throw controller.error("delta", e.detail());
  }
  return kind;
}

// Fixed gains act on deviations from the operating point, as designed ones do.
void about_operating_point(const OperatingModel& operating, Eigen::Index n,
                           const std::vector<TrackedReference>& references, NonlinearOn on,
                           FixedGains& g) {
  const OperatingPoint& op = operating.point;
  const Eigen::Index p = static_cast<Eigen::Index>(references.size());
  if ((op.x.array() != 0.0).any()) {
    g.x_op = op.x;
    if (p > 0) g.r_op = Eigen::VectorXd::Constant(1, op.x(references.front().state));
  }
  if ((op.u.array() != 0.0).any()) g.u_op = op.u;
  if (on == NonlinearOn::kError && p > 0) {
    const LinearModel& model = operating.model;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p, n);
    H(0, references.front().state) = 1.0;
    g.X_ss = command_generator_feedforward(model.A, model.B, H, g.L).x_ss;
  }
}

}  // namespace

FixedController read_fixed_controller(const Section& controller, const Section& smoothing,
                                      const PlantInfo& info, const OperatingModel& operating,
                                      const std::vector<TrackedReference>& references,
                                      NonlinearOn on) {
  FixedController out;
  FixedGains& g = out.gains;
  const Eigen::Index n = static_cast<Eigen::Index>(info.state_names.size());
  read_gains(controller, n, static_cast<Eigen::Index>(info.input_names.size()),
             static_cast<Eigen::Index>(references.size()), g);
  ParameterSet width;
  const SmoothingComponent& kind = read_fixed_smoothing(controller, smoothing, width, out);
  about_operating_point(operating, n, references, on, g);
  out.make = [g, kind = &kind, width, on] {
    return make_fixed_gain_controller(g, kind->build(width), on);
  };
  return out;
}

}  // namespace smc::compose
