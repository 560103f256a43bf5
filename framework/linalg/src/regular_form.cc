#include <smc/base/error.h>
#include <smc/linalg/regular_form.h>
#include <smc/linalg/svd.h>
#include <limits>
#include <sstream>

#include "factor.h"

namespace smc::linalg {

RegularForm regular_form(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double rank_tol) {
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  if (A.cols() != n || n == 0) {
    throw InvalidArgument("regular_form: A must be square and non-empty, got " +
                          std::to_string(A.rows()) + "x" + std::to_string(A.cols()));
  }
  if (B.rows() != n || m == 0) {
    throw InvalidArgument("regular_form: B must be " + std::to_string(n) + "xm with m >= 1, got " +
                          std::to_string(B.rows()) + "x" + std::to_string(m));
  }
  if (!A.allFinite() || !B.allFinite()) {
    throw InvalidArgument("regular_form: A or B has NaN or infinite entries");
  }
  if (m >= n) {
    throw InvalidArgument("regular_form: needs fewer inputs than states (m = " + std::to_string(m) +
                          ", n = " + std::to_string(n) +
                          "); with m >= n there is no sliding motion to design");
  }
  const Eigen::VectorXd sv = singular_values(B);
  const double tol = rank_tol > 0
                         ? rank_tol
                         : 100.0 * static_cast<double>(n) * std::numeric_limits<double>::epsilon();
  if (sv(0) == 0.0 || sv(m - 1) <= tol * sv(0)) {
    std::ostringstream msg;
    msg << "regular_form: B must have full column rank " << m << ", but its singular values are ["
        << sv.transpose() << "]; remove or combine the dependent inputs";
    throw InvalidArgument(msg.str());
  }
  const detail::Qr<double> qr = detail::householder_qr<double>(B);
  const Eigen::MatrixXd& Q = qr.Q;
  RegularForm rf;
  rf.T.resize(n, n);
  rf.T.topRows(n - m) = Q.rightCols(n - m).transpose();
  rf.T.bottomRows(m) = Q.leftCols(m).transpose();
  rf.B2 = qr.R.topRows(m);
  const Eigen::MatrixXd TA = rf.T * A * rf.T.transpose();
  const Eigen::Index r = n - m;
  rf.A11 = TA.topLeftCorner(r, r);
  rf.A12 = TA.topRightCorner(r, m);
  rf.A21 = TA.bottomLeftCorner(m, r);
  rf.A22 = TA.bottomRightCorner(m, m);
  return rf;
}

}  // namespace smc::linalg
