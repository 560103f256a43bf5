#include <smc/linalg/svd.h>

#include "svd_detail.h"

namespace smc::linalg {

using detail::check_finite;
using detail::kJacobiUpTo;
using detail::SquareSvd;

Svd svd(const Eigen::MatrixXd& M) {
  check_finite(M, "svd");
  Svd out;
  const Eigen::Index r = M.rows();
  const Eigen::Index c = M.cols();
  const Eigen::Index k = std::min(r, c);
  if (k == 0) {
    out.U = Eigen::MatrixXd::Zero(r, 0);
    out.V = Eigen::MatrixXd::Zero(c, 0);
    return out;
  }
  if (k > kJacobiUpTo) {
    const Eigen::BDCSVD<Eigen::MatrixXd> s(M, Eigen::ComputeThinU | Eigen::ComputeThinV);
    return {s.matrixU(), s.singularValues(), s.matrixV()};
  }
  if (r == c) {
    const SquareSvd<Eigen::MatrixXd> s(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    return {s.matrixU(), s.singularValues(), s.matrixV()};
  }
  // Tall T = Q R (T = M, or Mᵀ when M is wide), R = Ur S Vrᵀ: T = (Q Ur) S Vrᵀ.
  const bool tall = r > c;
  const Eigen::MatrixXd T = tall ? M : Eigen::MatrixXd(M.transpose());
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(T);
  const Eigen::MatrixXd R = qr.matrixQR().topRows(k).triangularView<Eigen::Upper>();
  const SquareSvd<Eigen::MatrixXd> s(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(T.rows(), k);
  const Eigen::MatrixXd left = Q * s.matrixU();
  out.S = s.singularValues();
  out.U = tall ? left : Eigen::MatrixXd(s.matrixV());
  out.V = tall ? Eigen::MatrixXd(s.matrixV()) : left;
  return out;
}

Eigen::VectorXd singular_values(const Eigen::MatrixXd& M) {
  return detail::values(M, "singular_values");
}

}  // namespace smc::linalg
