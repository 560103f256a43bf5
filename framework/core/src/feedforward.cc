#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/feedforward.h>
#include <Eigen/LU>
#include <Eigen/QR>
#include <limits>
#include <utility>

namespace smc {

Feedforward command_generator_feedforward(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                          const Eigen::MatrixXd& H, const Eigen::MatrixXd& L) {
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  const Eigen::Index p = H.rows();
  if (A.cols() != n || B.rows() != n || H.cols() != n || p == 0 || L.rows() != m || L.cols() != n) {
    throw InvalidArgument("command_generator_feedforward: sizes disagree (A " +
                          std::to_string(A.rows()) + "x" + std::to_string(A.cols()) + ", B " +
                          std::to_string(B.rows()) + "x" + std::to_string(m) + ", H " +
                          std::to_string(p) + "x" + std::to_string(H.cols()) + ", L " +
                          std::to_string(L.rows()) + "x" + std::to_string(L.cols()) + ")");
  }
  if (!A.allFinite() || !B.allFinite() || !H.allFinite() || !L.allFinite()) {
    throw InvalidArgument("command_generator_feedforward: non-finite entries");
  }
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n + p, n + m);
  S.topLeftCorner(n, n) = A;
  S.topRightCorner(n, m) = B;
  S.bottomLeftCorner(p, n) = H;
  Feedforward ff;
  ff.H = H;
  // [Ω12; Ω22] = [A B; H 0]⁺ [0; I]: only these columns of the (pseudo-)inverse are needed.
  Eigen::MatrixXd target = Eigen::MatrixXd::Zero(n + p, p);
  target.bottomRows(p).setIdentity();
  Eigen::MatrixXd stacked;
  if (p == m) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(S);
    if (lu.rcond() > 1e-13) {
      stacked = lu.solve(target);
      ff.square = stacked.allFinite();  // an exactly singular S fools rcond()
    }
  }
  bool solved = ff.square;
  if (!solved && p < m) {
    // Wide S: with Sᵀ = Q R, z = Q R⁻ᵀ target lies in range(Sᵀ), so if it solves S z = target it
    // is the minimum-norm solution S⁺ target. That holds when S has full row rank; otherwise
    // (R singular or the residual not at rounding level) the decomposition below decides.
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(S.transpose());
    const auto R = qr.matrixQR().topRows(n + p).triangularView<Eigen::Upper>();
    if (qr.matrixQR().diagonal().cwiseAbs().minCoeff() > 0.0) {
      Eigen::MatrixXd z = Eigen::MatrixXd::Zero(n + m, p);
      z.topRows(n + p) = R.transpose().solve(target);
      z.applyOnTheLeft(qr.householderQ());
      const double tol = 100.0 * static_cast<double>(n + m) *
                         std::numeric_limits<double>::epsilon() * S.norm() * z.norm();
      if (z.allFinite() && (S * z - target).norm() <= tol) {
        stacked = std::move(z);
        solved = true;
      }
    }
  }
  if (!solved) {
    // Minimum-norm least-squares solution, i.e. the Moore-Penrose pseudo-inverse applied to the
    // target, by a rank-revealing complete orthogonal decomposition (cheaper than an SVD).
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(S);
    stacked = cod.solve(target);
  }
  ff.x_ss = stacked.topRows(n);
  ff.u_ss = stacked.bottomRows(m);
  ff.F = ff.u_ss - L * ff.x_ss;
  ff.residual = (S * stacked - target).norm();
  if (ff.residual > 1e-8) {
    throw DesignError(DesignError::Stage::kFeedforward,
                      "the tracked output(s) cannot be held at a constant command: [A B; H 0] "
                      "has no right inverse (residual " +
                          format_number(ff.residual) +
                          "), i.e. the plant has a transmission zero at s = 0 from the inputs to "
                          "these outputs. Track other states, or fewer outputs than inputs");
  }
  return ff;
}

}  // namespace smc
