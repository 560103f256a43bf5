#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/linearize.h>
#include <cmath>
#include <limits>

namespace smc {

LinearModel linearize(const Plant& plant, const Eigen::VectorXd& x0, const Eigen::VectorXd& u0,
                      double t) {
  const Eigen::Index n = plant.num_states();
  const Eigen::Index m = plant.num_inputs();
  if (!plant.configured()) throw InvalidArgument("linearize: the plant is not configured");
  if (x0.size() != n || u0.size() != m) {
    throw InvalidArgument("linearize: the operating point must have " + plural(n, "state") +
                          " and " + plural(m, "input"));
  }
  const double scale = std::cbrt(std::numeric_limits<double>::epsilon());
  LinearModel model;
  model.A.resize(n, n);
  model.B.resize(n, m);
  Eigen::VectorXd x = x0;
  Eigen::VectorXd u = u0;
  Eigen::VectorXd fp(n);
  Eigen::VectorXd fm(n);
  for (Eigen::Index j = 0; j < n + m; ++j) {
    double& z = j < n ? x(j) : u(j - n);
    const double z0 = z;
    const double h = scale * std::max(1.0, std::abs(z0));
    z = z0 + h;
    plant.derivatives(t, x, u, fp);
    z = z0 - h;
    plant.derivatives(t, x, u, fm);
    z = z0;
    const Eigen::VectorXd column = (fp - fm) / (2.0 * h);
    if (!column.allFinite()) {
      throw InvalidArgument(
          "linearize: the plant's derivatives are not finite near the "
          "operating point");
    }
    if (j < n) {
      model.A.col(j) = column;
    } else {
      model.B.col(j - n) = column;
    }
  }
  const PlantInfo info = plant.info();
  model.state_names = info.state_names;
  model.input_names = info.input_names;
  return model;
}

// A plant without a model of its own is linearized numerically about its operating point;
// defined here, beside linearize(), so that the plant does not depend on its linearization.
LinearModel Plant::do_linear_model() const {
  const OperatingPoint op = operating_point();
  return linearize(*this, op.x, op.u);
}

}  // namespace smc
