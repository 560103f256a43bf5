#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/integral_action.h>
#include <Eigen/QR>
#include <algorithm>

namespace smc {

LinearModel integral_augmented(const LinearModel& plant, const Eigen::MatrixXd& H,
                               const std::vector<std::string>& outputs) {
  const Eigen::Index n = plant.num_states(), m = plant.num_inputs(), p = H.rows();
  if (H.cols() != n || static_cast<Eigen::Index>(outputs.size()) != p || p == 0) {
    throw InvalidArgument("integral action: H must be p x " + std::to_string(n) +
                          " with p >= 1 named outputs, got " + std::to_string(H.rows()) + "x" +
                          std::to_string(H.cols()) + " for " + plural(outputs.size(), "name"));
  }
  LinearModel a;
  a.A = Eigen::MatrixXd::Zero(p + n, p + n);
  a.A.topRightCorner(p, n) = -H;
  a.A.bottomRightCorner(n, n) = plant.A;
  a.B = Eigen::MatrixXd::Zero(p + n, m);
  a.B.bottomRows(n) = plant.B;
  for (const std::string& y : outputs) {
    const std::string name = "int_" + y;
    if (std::find(plant.state_names.begin(), plant.state_names.end(), name) !=
        plant.state_names.end()) {
      throw InvalidArgument("integral action: the plant already has a state named '" + name +
                            "', the name of the integral of " + y + "'s error; rename it");
    }
    a.state_names.push_back(name);
  }
  a.state_names.insert(a.state_names.end(), plant.state_names.begin(), plant.state_names.end());
  a.input_names = plant.input_names;
  return a;
}

Eigen::MatrixXd output_matrix(const LinearModel& model, const std::vector<std::string>& outputs) {
  Eigen::MatrixXd H =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(outputs.size()), model.num_states());
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    H(static_cast<Eigen::Index>(i), state_index(model, outputs[i])) = 1.0;
  }
  return H;
}

LinearModel integral_augmented(const LinearModel& plant, const std::vector<std::string>& outputs) {
  return integral_augmented(plant, output_matrix(plant, outputs), outputs);
}

UncertaintyBounds integral_augmented(const UncertaintyBounds& b, Eigen::Index p) {
  const auto rows = [p](const Eigen::MatrixXd& M) {
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(p + M.rows(), M.cols());
    out.bottomRows(M.rows()) = M;
    return out;
  };
  UncertaintyBounds a = b;
  if (b.delta_A) {
    a.delta_A = Eigen::MatrixXd::Zero(p + b.delta_A->rows(), p + b.delta_A->cols());
    a.delta_A->bottomRightCorner(b.delta_A->rows(), b.delta_A->cols()) = *b.delta_A;
  }
  if (b.delta_B) a.delta_B = rows(*b.delta_B);
  if (b.C) a.C = rows(*b.C);
  return a;
}

std::string integral_action_refusal(const LinearModel& plant, const Eigen::MatrixXd& H) {
  const Eigen::Index n = plant.num_states(), m = plant.num_inputs(), p = H.rows();
  if (p > m) {
    return "integral action on " + plural(p, "output") +
           " needs at least as many inputs; the "
           "plant has " +
           plural(m, "input");
  }
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n + p, n + m);
  R.topLeftCorner(n, n) = plant.A;
  R.topRightCorner(n, m) = plant.B;
  R.bottomLeftCorner(p, n) = H;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(R);
  qr.setThreshold(1e-10);
  if (qr.rank() < n + p) {
    return "the integrals of the tracked outputs cannot be driven: [A B; H 0] has rank " +
           std::to_string(qr.rank()) + " < n + p = " + std::to_string(n + p) +
           " (a transmission zero at s = 0 from the inputs to the outputs, so no constant "
           "input holds them at an arbitrary command)";
  }
  return {};
}

}  // namespace smc
