#pragma once
// Shared by svd.cc (real) and svd_complex.cc, each instantiating its own scalar type, so that
// the two costliest templates of the build compile in parallel.

#include <smc/base/error.h>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <string>

namespace smc::linalg::detail {

// Square matrices up to this order go to one-sided Jacobi without a QR preconditioner; larger
// ones to Eigen's divide and conquer (BDCSVD), several times faster there. Both are
// instantiated in svd.cc and svd_complex.cc only: BDCSVD costs about 25 s of compile time per
// instantiation.
constexpr Eigen::Index kJacobiUpTo = 16;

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
  const Matrix R = square_factor(M);
  if (R.rows() > kJacobiUpTo) return Eigen::BDCSVD<Matrix>(R).singularValues();
  return SquareSvd<Matrix>(R).singularValues();
}

}  // namespace smc::linalg::detail
