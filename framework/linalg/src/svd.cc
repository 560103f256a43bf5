#include <smc/linalg/svd.h>

#include <smc/base/error.h>
#include <Eigen/SVD>
#include <algorithm>
#include <string>

#include "factor.h"

namespace smc::linalg {

namespace {

// Square matrices up to this order go to one-sided Jacobi without a QR preconditioner; larger
// ones to Eigen's divide and conquer (BDCSVD), several times faster there. Both are
// instantiated here only, for real matrices only: BDCSVD costs about 25 s of compile time per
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
  return detail::householder_qr<typename Matrix::Scalar>(tall, 0).R.topRows(tall.cols());
}

template <typename Matrix>
Eigen::VectorXd values(const Matrix& M, const char* caller) {
  check_finite(M, caller);
  if (M.size() == 0) return Eigen::VectorXd();
  const Matrix R = square_factor(M);
  if (R.rows() > kJacobiUpTo) return Eigen::BDCSVD<Matrix>(R).singularValues();
  return SquareSvd<Matrix>(R).singularValues();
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
  const detail::Qr<double> qr = detail::householder_qr<double>(T, k);
  const Eigen::MatrixXd R = qr.R.topRows(k);
  const SquareSvd<Eigen::MatrixXd> s(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::MatrixXd left = qr.Q * s.matrixU();
  out.S = s.singularValues();
  out.U = tall ? left : Eigen::MatrixXd(s.matrixV());
  out.V = tall ? Eigen::MatrixXd(s.matrixV()) : left;
  return out;
}

Eigen::VectorXd singular_values(const Eigen::MatrixXd& M) {
  return values(M, "singular_values");
}

Eigen::VectorXd singular_values(const Eigen::MatrixXcd& M) {
  check_finite(M, "singular_values");
  // The real embedding [Re −Im; Im Re] has the singular values of M, each twice (M = U S Vᴴ
  // gives it the real SVD [Ur −Ui; Ui Ur] (S ⊕ S) [Vr −Vi; Vi Vr]ᵀ), so one real SVD serves
  // both: a complex instantiation of Eigen's SVDs would add about 50 s to every build.
  const Eigen::Index r = M.rows();
  const Eigen::Index c = M.cols();
  Eigen::MatrixXd embedding(2 * r, 2 * c);
  embedding << M.real(), -M.imag(), M.imag(), M.real();
  const Eigen::VectorXd doubled = values(embedding, "singular_values");
  Eigen::VectorXd out(std::min(r, c));
  for (Eigen::Index i = 0; i < out.size(); ++i) out(i) = doubled(2 * i);
  return out;
}

}  // namespace smc::linalg
