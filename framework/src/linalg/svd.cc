#include <smc/error.h>
#include <smc/linalg/svd.h>
#include <Eigen/QR>
#include <Eigen/SVD>

namespace smc::linalg {

namespace {

// Eigen's JacobiSVD without its QR preconditioner instantiates about a tenth of what the
// preconditioned JacobiSVD or BDCSVD do (a build-time choice); the reduction to a square
// factor that the preconditioner would make is done here explicitly.
template <typename Matrix>
using SquareSvd = Eigen::JacobiSVD<Matrix, Eigen::NoQRPreconditioner>;

template <typename Matrix>
void check_finite(const Matrix& M, const char* caller) {
  if (!M.allFinite()) {
    throw InvalidArgument(std::string(caller) + ": the matrix has NaN or infinite entries");
  }
}

// The square factor R (k×k) of M or Mᴴ with the same singular values.
template <typename Matrix>
Matrix square_factor(const Matrix& M) {
  if (M.rows() == M.cols()) return M;
  const Matrix tall = M.rows() > M.cols() ? M : Matrix(M.adjoint());
  const Eigen::HouseholderQR<Matrix> qr(tall);
  const Eigen::Index k = tall.cols();
  return qr.matrixQR().topRows(k).template triangularView<Eigen::Upper>();
}

template <typename Matrix>
Eigen::VectorXd values(const Matrix& M, const char* caller) {
  check_finite(M, caller);
  if (M.size() == 0) return Eigen::VectorXd();
  return SquareSvd<Matrix>(square_factor(M)).singularValues();
}

}  // namespace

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
  return values(M, "singular_values");
}

Eigen::VectorXd singular_values(const Eigen::MatrixXcd& M) {
  return values(M, "singular_values");
}

}  // namespace smc::linalg
