#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/unit_vector_law.h>
#include <smc/linalg/lyap.h>
#include <smc/linalg/real_schur.h>
#include <Eigen/LU>
#include <sstream>

namespace smc {

void check_reaching_dynamics(const Eigen::MatrixXd& Lambda3_star) {
  if (Lambda3_star.rows() == 0 || Lambda3_star.rows() != Lambda3_star.cols() ||
      !Lambda3_star.allFinite()) {
    throw ParameterError("unit_vector", "lambda",
                         "Λ3* must be a finite, non-empty square matrix, got " +
                             std::to_string(Lambda3_star.rows()) + "x" +
                             std::to_string(Lambda3_star.cols()));
  }
  const Eigen::VectorXcd eig = linalg::eigenvalues(Lambda3_star);
  if (eig.real().maxCoeff() >= 0.0) {
    throw ParameterError("unit_vector", "lambda",
                         "Λ3* must be Hurwitz (every eigenvalue with a negative real part) for "
                         "the sliding mode to be reached; its eigenvalues are " +
                             format_complex_list(eig) + ". Use e.g. lambda = [-3.0, -3.0]");
  }
}

UnitVectorGains unit_vector_law(const linalg::RegularForm& rf, const Eigen::MatrixXd& K,
                                const Eigen::MatrixXd& Lambda3_star) {
  const Eigen::Index n = rf.n();
  const Eigen::Index m = rf.m();
  const Eigen::Index r = n - m;
  if (K.rows() != m || K.cols() != r || !K.allFinite()) {
    throw InvalidArgument("unit_vector_law: K must be finite and " + std::to_string(m) + "x" +
                          std::to_string(r));
  }
  if (Lambda3_star.rows() != m) {
    throw ParameterError("unit_vector", "lambda",
                         "Λ3* must be " + std::to_string(m) + "x" + std::to_string(m) +
                             " (one row per input), got " + std::to_string(Lambda3_star.rows()) +
                             "x" + std::to_string(Lambda3_star.cols()));
  }
  check_reaching_dynamics(Lambda3_star);

  UnitVectorGains g;
  g.Lambda3_star = Lambda3_star;
  g.Lambda1 = rf.A11 - rf.A12 * K;
  g.Lambda2 = K * g.Lambda1 + rf.A21 - rf.A22 * K;
  g.Lambda3 = K * rf.A12 + rf.A22;
  const Eigen::PartialPivLU<Eigen::MatrixXd> b2(rf.B2);
  Eigen::MatrixXd blocks(m, n);
  blocks << g.Lambda2, g.Lambda3 - Lambda3_star;
  g.Theta = b2.solve(blocks);
  g.T2 = Eigen::MatrixXd::Identity(n, n);
  g.T2.bottomLeftCorner(m, r) = K;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
  g.P1 = linalg::lyap(Lambda3_star.transpose(), I);
  g.lyapunov_residual = linalg::lyap_residual(Lambda3_star.transpose(), I, g.P1);
  // T2 T = [I 0; K I] T without the products by the identity and zero blocks.
  Eigen::MatrixXd T2T = rf.T;
  T2T.bottomRows(m).noalias() += K * rf.T.topRows(r);
  g.L = -g.Theta * T2T;
  g.M = g.P1 * T2T.bottomRows(m);
  g.N = -b2.solve(g.M);
  return g;
}

double reaching_identity_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                  const Eigen::MatrixXd& G, const Eigen::MatrixXd& L,
                                  const Eigen::MatrixXd& Lambda3_star) {
  const Eigen::MatrixXd lhs = G * (A + B * L);
  const double scale = G.norm() * (A.norm() + (B * L).norm());
  const double num = (lhs - Lambda3_star * G).norm();
  return scale > 0 ? num / scale : num;
}

}  // namespace smc
