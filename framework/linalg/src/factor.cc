#include "factor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace smc::linalg::detail {

namespace {

// |x|² of one entry.
double abs2(double x) {
  return x * x;
}
double abs2(const std::complex<double>& x) {
  return std::norm(x);
}

// x / |x|, 1 for x = 0: the phase a reflector gives its pivot.
double phase(double x) {
  return x < 0.0 ? -1.0 : 1.0;
}
std::complex<double> phase(const std::complex<double>& x) {
  const double a = std::abs(x);
  return a == 0.0 ? std::complex<double>(1.0) : x / a;
}

}  // namespace

template <typename Scalar>
Qr<Scalar> householder_qr(const DenseMatrix<Scalar>& M, Eigen::Index q_columns) {
  using Matrix = DenseMatrix<Scalar>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const Eigen::Index n = M.rows();
  const Eigen::Index k = M.cols();
  const Eigen::Index c = q_columns < 0 ? n : std::min(q_columns, n);
  Qr<Scalar> out{Matrix::Identity(n, c), M};
  Matrix& R = out.R;
  // Column j: H = I − 2 u uᴴ / (uᴴ u), u = x + phase(x₀) ‖x‖ e₀, maps x = R(j:n, j) to
  // −phase(x₀) ‖x‖ e₀. The reflectors are kept to build Q = H₀ H₁ … afterwards.
  const Eigen::Index steps = std::min(n - 1, k);
  std::vector<Vector> reflectors;
  std::vector<double> scales;  // 2 / (uᴴ u), 0 for H = I.
  reflectors.reserve(static_cast<std::size_t>(std::max<Eigen::Index>(steps, 0)));
  for (Eigen::Index j = 0; j < steps; ++j) {
    Vector u = R.col(j).tail(n - j);
    const double norm = u.norm();
    if (norm == 0.0) {
      reflectors.emplace_back();
      scales.push_back(0.0);
      continue;
    }
    u(0) += phase(u(0)) * norm;
    const double scale = 2.0 / u.squaredNorm();
    auto block = R.bottomRightCorner(n - j, k - j);
    const Eigen::Matrix<Scalar, 1, Eigen::Dynamic> w = scale * (u.adjoint() * block);
    block.noalias() -= u * w;
    for (Eigen::Index i = j + 1; i < n; ++i) R(i, j) = Scalar(0);  // Exact zeros below.
    reflectors.push_back(std::move(u));
    scales.push_back(scale);
  }
  // The first c columns of Q = H₀ H₁ … H_{s−1}, applied to I from the last reflector back:
  // H_j leaves alone the columns before j of the product so far, which are those of I.
  Matrix& Q = out.Q;
  for (Eigen::Index j = std::min(steps, c) - 1; j >= 0; --j) {
    const double scale = scales[static_cast<std::size_t>(j)];
    if (scale == 0.0) continue;
    const Vector& u = reflectors[static_cast<std::size_t>(j)];
    auto block = Q.bottomRightCorner(n - j, c - j);
    const Eigen::Matrix<Scalar, 1, Eigen::Dynamic> w = scale * (u.adjoint() * block);
    block.noalias() -= u * w;
  }
  return out;
}

template <typename Scalar>
Lu<Scalar>::Lu(const DenseMatrix<Scalar>& A) : lu_(A), perm_(A.rows()) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index j = 0; j < n; ++j) norm1_ = std::max(norm1_, A.col(j).cwiseAbs().sum());
  for (Eigen::Index i = 0; i < n; ++i) perm_(i) = i;
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::Index pivot = j;
    double largest = abs2(lu_(j, j));
    for (Eigen::Index i = j + 1; i < n; ++i) {
      if (abs2(lu_(i, j)) > largest) {
        largest = abs2(lu_(i, j));
        pivot = i;
      }
    }
    if (pivot != j) {
      lu_.row(j).swap(lu_.row(pivot));
      std::swap(perm_(j), perm_(pivot));
    }
    const Scalar d = lu_(j, j);
    if (d == Scalar(0)) continue;  // A zero column below: nothing to eliminate.
    for (Eigen::Index i = j + 1; i < n; ++i) lu_(i, j) /= d;
    lu_.bottomRightCorner(n - j - 1, n - j - 1).noalias() -=
        lu_.col(j).tail(n - j - 1) * lu_.row(j).tail(n - j - 1);
  }
}

template <typename Scalar>
double Lu<Scalar>::log_abs_det() const {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < lu_.rows(); ++i) sum += std::log(std::abs(lu_(i, i)));
  return sum;
}

template <typename Scalar>
DenseMatrix<Scalar> Lu<Scalar>::solve(const DenseMatrix<Scalar>& B) const {
  const Eigen::Index n = lu_.rows();
  DenseMatrix<Scalar> X(n, B.cols());
  for (Eigen::Index i = 0; i < n; ++i) X.row(i) = B.row(perm_(i));
  // L y = P B (unit lower), then U X = y.
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < i; ++k) X.row(i) -= lu_(i, k) * X.row(k);
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    for (Eigen::Index k = i + 1; k < n; ++k) X.row(i) -= lu_(i, k) * X.row(k);
    X.row(i) /= lu_(i, i);
  }
  return X;
}

template <typename Scalar>
DenseMatrix<Scalar> Lu<Scalar>::inverse() const {
  return solve(DenseMatrix<Scalar>::Identity(lu_.rows(), lu_.rows()));
}

template <typename Scalar>
double Lu<Scalar>::rcond() const {
  if (lu_.rows() == 0) return 1.0;
  const DenseMatrix<Scalar> inv = inverse();
  if (!inv.allFinite() || !(norm1_ > 0.0)) return 0.0;
  double inv_norm1 = 0.0;
  for (Eigen::Index j = 0; j < inv.cols(); ++j) {
    inv_norm1 = std::max(inv_norm1, inv.col(j).cwiseAbs().sum());
  }
  return 1.0 / (norm1_ * inv_norm1);
}

Cholesky::Cholesky(const Eigen::MatrixXd& A) : L_(Eigen::MatrixXd::Zero(A.rows(), A.cols())) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = A(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= L_(j, k) * L_(j, k);
    if (!(d > 0.0)) {
      ok_ = false;
      return;
    }
    const double ljj = std::sqrt(d);
    L_(j, j) = ljj;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double v = A(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= L_(i, k) * L_(j, k);
      L_(i, j) = v / ljj;
    }
  }
}

Eigen::MatrixXd Cholesky::solve(const Eigen::MatrixXd& B) const {
  const Eigen::Index n = L_.rows();
  Eigen::MatrixXd X = B;
  for (Eigen::Index i = 0; i < n; ++i) {  // L Y = B
    for (Eigen::Index k = 0; k < i; ++k) X.row(i) -= L_(i, k) * X.row(k);
    X.row(i) /= L_(i, i);
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {  // Lᵀ X = Y
    for (Eigen::Index k = i + 1; k < n; ++k) X.row(i) -= L_(k, i) * X.row(k);
    X.row(i) /= L_(i, i);
  }
  return X;
}

template Qr<double> householder_qr(const DenseMatrix<double>&, Eigen::Index);
template Qr<std::complex<double>> householder_qr(const DenseMatrix<std::complex<double>>&,
                                                 Eigen::Index);
template class Lu<double>;
template class Lu<std::complex<double>>;

}  // namespace smc::linalg::detail
