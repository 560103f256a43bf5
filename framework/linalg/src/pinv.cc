#include <smc/base/error.h>
#include <smc/linalg/pinv.h>
#include <smc/linalg/svd.h>
#include <algorithm>
#include <limits>
#include <string>

namespace smc::linalg {

namespace {

void check_finite(const Eigen::MatrixXd& M, const char* caller) {
  if (!M.allFinite()) {
    throw InvalidArgument(std::string(caller) + ": the matrix has NaN or infinite entries");
  }
}

// Absolute threshold: singular values at or below it count as zero.
double threshold(const Eigen::MatrixXd& M, const Eigen::VectorXd& sv, double rtol) {
  if (sv.size() == 0) return 0.0;
  const double rel = rtol >= 0.0 ? rtol
                                 : static_cast<double>(std::max(M.rows(), M.cols())) *
                                       std::numeric_limits<double>::epsilon();
  return rel * sv(0);
}

Eigen::Index count_above(const Eigen::VectorXd& sv, double tol) {
  // Singular values are sorted in decreasing order.
  Eigen::Index r = 0;
  while (r < sv.size() && sv(r) > tol) ++r;
  return r;
}

}  // namespace

Eigen::MatrixXd pinv(const Eigen::MatrixXd& M, double rtol) {
  check_finite(M, "pinv");
  if (M.size() == 0) return Eigen::MatrixXd::Zero(M.cols(), M.rows());
  const Svd d = svd(M);
  const Eigen::Index r = count_above(d.S, threshold(M, d.S, rtol));
  // M⁺ = V_r Σ_r⁻¹ U_rᵀ.
  return d.V.leftCols(r) * d.S.head(r).cwiseInverse().asDiagonal() * d.U.leftCols(r).transpose();
}

Eigen::Index rank(const Eigen::MatrixXd& M, double rtol) {
  check_finite(M, "rank");
  if (M.size() == 0) return 0;
  const Eigen::VectorXd sv = singular_values(M);
  return count_above(sv, threshold(M, sv, rtol));
}

}  // namespace smc::linalg
