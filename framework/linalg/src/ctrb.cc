#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/linalg/ctrb.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/svd.h>
#include <algorithm>
#include <cmath>
#include <string>

namespace smc::linalg {

namespace {

using Complex = std::complex<double>;

void check_pair(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const char* caller) {
  const std::string who(caller);
  if (A.rows() != A.cols()) {
    throw InvalidArgument(who + ": A must be square, got " + std::to_string(A.rows()) + "x" +
                          std::to_string(A.cols()));
  }
  if (B.rows() != A.rows()) {
    throw InvalidArgument(who + ": B must have " + std::to_string(A.rows()) + " rows like A, got " +
                          std::to_string(B.rows()) + "x" + std::to_string(B.cols()));
  }
  if (!A.allFinite() || !B.allFinite()) {
    throw InvalidArgument(who + ": A or B has NaN or infinite entries");
  }
}

}  // namespace

Eigen::MatrixXd ctrb(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  check_pair(A, B, "ctrb");
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  Eigen::MatrixXd C(n, n * m);
  if (n == 0 || m == 0) return C;
  C.leftCols(m) = B;
  for (Eigen::Index k = 1; k < n; ++k) C.middleCols(k * m, m) = A * C.middleCols((k - 1) * m, m);
  return C;
}

std::vector<Complex> uncontrollable_modes(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                          double tol) {
  check_pair(A, B, "uncontrollable_modes");
  if (!(tol >= 0.0) || !std::isfinite(tol)) {
    throw InvalidArgument("uncontrollable_modes: tol must be finite and >= 0, got " +
                          format_number(tol));
  }
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  std::vector<Complex> modes;
  if (n == 0) return modes;

  Eigen::MatrixXcd AB(n, n + m);
  AB << A.cast<Complex>(), B.cast<Complex>();
  const double scale = singular_values(Eigen::MatrixXd(AB.real()))(0);
  const double threshold = tol * scale;
  // Computed copies of one semisimple eigenvalue agree to roundoff; report such a mode once.
  const double same = 1e-8 * std::max(1.0, scale);

  // Eigenvalues of a real A come in exact conjugate pairs: test the upper one of each.
  const Eigen::VectorXcd eigenvalues = linalg::eigenvalues(A);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Complex lambda = eigenvalues(i);
    if (lambda.imag() < 0.0) continue;
    // [A − λI, B] is n×(n+m): its n-th singular value is the distance to rank deficiency.
    double sigma_min = 0.0;
    if (lambda.imag() == 0.0) {
      Eigen::MatrixXd M = AB.real();
      M.leftCols(n).diagonal().array() -= lambda.real();
      sigma_min = singular_values(M)(n - 1);
    } else {
      Eigen::MatrixXcd M = AB;
      M.leftCols(n).diagonal().array() -= lambda;
      sigma_min = singular_values(M)(n - 1);
    }
    if (sigma_min > threshold) continue;
    for (const Complex mode : {lambda, std::conj(lambda)}) {
      const bool seen = std::any_of(modes.begin(), modes.end(),
                                    [&](const Complex& mu) { return std::abs(mu - mode) <= same; });
      if (!seen) modes.push_back(mode);
    }
  }
  return modes;
}

bool is_controllable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol) {
  return uncontrollable_modes(A, B, tol).empty();
}

bool is_stabilizable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol) {
  const std::vector<Complex> modes = uncontrollable_modes(A, B, tol);
  return std::none_of(modes.begin(), modes.end(),
                      [](const Complex& lambda) { return lambda.real() >= 0.0; });
}

}  // namespace smc::linalg
