#include <smc/compose/uncertainty_config.h>

#include <smc/base/format.h>
#include <smc/core/linearize.h>
#include <algorithm>
#include <cmath>

namespace smc::compose {

namespace {

// ΔA, ΔB from the truth: its model at the operating point minus the nominal one.
void mismatch_from_truth(const Plant& truth_plant, const OperatingModel& operating,
                         UncertaintyBounds& b) {
  const LinearModel& nominal = operating.model;
  const LinearModel truth = linearize(truth_plant, operating.point.x, operating.point.u);
  b.delta_A = truth.A - nominal.A;
  b.delta_B = truth.B - nominal.B;
  // Central differences of a linear model are exact up to rounding: drop that noise.
  const double tol_a = 1e-8 * std::max(1.0, nominal.A.cwiseAbs().maxCoeff());
  const double tol_b = 1e-8 * std::max(1.0, nominal.B.cwiseAbs().maxCoeff());
  *b.delta_A = b.delta_A->unaryExpr([&](double v) { return std::abs(v) < tol_a ? 0.0 : v; });
  *b.delta_B = b.delta_B->unaryExpr([&](double v) { return std::abs(v) < tol_b ? 0.0 : v; });
}

// The matched disturbance of [uncertainty]: its input matrix C (n rows) and bounds.
void read_matched_disturbance(const Section& u, Eigen::Index n, UncertaintyBounds& b) {
  if (u.has("C")) {
    b.C = u.matrix("C");
    u.check_magnitude("C", *b.C);
  }
  if (b.C && b.C->rows() != n) {
    throw u.error("C",
                  "must have " + plural(n, "row") + " (one per state), got " + u.describe("C"));
  }
  b.v_max = u.number_or("v_max", 0.0);
  b.w_max = u.number_or("w_max", 0.0);
  u.check_magnitude("v_max", b.v_max);
  u.check_magnitude("w_max", b.w_max);
  if (b.v_max < 0.0) throw u.error("v_max", "must be >= 0");
  if (b.w_max < 0.0) throw u.error("w_max", "must be >= 0");
  if (b.v_max > 0.0 && !b.C) throw u.error("v_max", "needs the disturbance input matrix C");
}

}  // namespace

std::optional<UncertaintyBounds> read_uncertainty(const Section& u, const Plant& truth_plant,
                                                  const OperatingModel& operating,
                                                  std::string& origin) {
  const LinearModel& nominal = operating.model;
  if (!u.present()) return std::nullopt;
  u.allow_only({"from_truth", "delta_A", "delta_B", "C", "v_max", "w_max"});
  UncertaintyBounds b;
  const Eigen::Index n = nominal.num_states();
  const Eigen::Index m = nominal.num_inputs();
  bool from_truth = false;
  if (u.has("from_truth")) {
    const std::optional<bool> flag = u.node("from_truth").value<bool>();
    if (!u.node("from_truth").is_boolean() || !flag) {
      throw u.error("from_truth", "must be true or false");
    }
    from_truth = *flag;
  }
  if (from_truth && (u.has("delta_A") || u.has("delta_B"))) {
    throw u.error("from_truth", "give either from_truth = true or delta_A/delta_B, not both");
  }
  if (from_truth) {
    mismatch_from_truth(truth_plant, operating, b);
    origin =
        "from_truth: the truth ([plant.params], then [plant.truth]) linearized at the operating "
        "point minus the nominal model";
  } else {
    const auto sized = [&](const std::string& key, Eigen::Index rows, Eigen::Index cols) {
      const Eigen::MatrixXd M = u.matrix(key);
      u.check_magnitude(key, M);
      if (M.rows() != rows || (cols > 0 && M.cols() != cols)) {
        throw u.error(key, "must be " + std::to_string(rows) + "x" +
                               (cols > 0 ? std::to_string(cols) : std::string("l")) + ", got " +
                               u.describe(key));
      }
      return M;
    };
    if (u.has("delta_A")) b.delta_A = sized("delta_A", n, n);
    if (u.has("delta_B")) b.delta_B = sized("delta_B", n, m);
    origin = "declared delta_A/delta_B";
  }
  read_matched_disturbance(u, n, b);
  return b;
}

}  // namespace smc::compose
