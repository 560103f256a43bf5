#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/linalg/c2d.h>
#include <smc/linalg/expm.h>
#include <cmath>
#include <string>

namespace smc::linalg {

namespace {

std::string size_of(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

}  // namespace

SampledModel c2d(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T) {
  const Eigen::Index n = A.rows();
  if (n == 0 || A.cols() != n) {
    throw InvalidArgument("c2d: A must be square and not empty, got " + size_of(A));
  }
  if (B.rows() != n) {
    throw InvalidArgument("c2d: B must have " + std::to_string(n) + " rows like A, got " +
                          size_of(B));
  }
  if (!A.allFinite() || !B.allFinite()) {
    throw InvalidArgument("c2d: A or B has NaN or infinite entries");
  }
  if (!(std::isfinite(T) && T > 0.0)) {
    throw InvalidArgument("c2d: the sample period T must be finite and > 0, got " +
                          format_number(T));
  }
  // e^{M T} for M = [[A, B], [0, 0]] is [[Phi, Gamma], [0, I]].
  const Eigen::Index m = B.cols();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * T;
  M.topRightCorner(n, m) = B * T;
  if (!M.allFinite()) {
    throw InvalidArgument("c2d: A T or B T overflows for T = " + format_number(T) +
                          "; use a shorter sample period");
  }
  Eigen::MatrixXd E;
  try {
    E = expm(M);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("c2d: ") + e.what());
  }
  SampledModel model;
  model.Phi = E.topLeftCorner(n, n);
  model.Gamma = E.topRightCorner(n, m);
  model.T = T;
  return model;
}

}  // namespace smc::linalg
