#pragma once
// Dense factorizations of the small matrices of a design: Householder QR with the complete Q,
// LU with partial pivoting, for real and complex matrices, and Cholesky for real ones. Internal to
// linalg (place.cc, regular_form.cc, svd.cc, care.cc); Eigen's own decompositions cost tens of
// seconds of compile time for every scalar type and every file that instantiates them, these are
// compiled once.

#include <Eigen/Core>
#include <complex>

namespace smc::linalg::detail {

template <typename Scalar>
using DenseMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

/// M = Q R for an n×k M: Q is n×n unitary (the product of k Householder reflections), R is
/// n×k with zeros below its diagonal. The last n − k columns of Q span the null space of Mᴴ
/// when M has full column rank. With fewer columns asked for, Q holds only the first ones
/// (the thin factor for min(n, k), none for 0).
template <typename Scalar>
struct Qr {
  DenseMatrix<Scalar> Q, R;
};

/// The QR of M (any shape; an empty M gives Q = I) with the first `q_columns` columns of Q,
/// all n when negative. @throws nothing; q_columns above n counts as n.
template <typename Scalar>
Qr<Scalar> householder_qr(const DenseMatrix<Scalar>& M, Eigen::Index q_columns = -1);

/// P A = L U with partial pivoting (the largest |entry| of the column) for a square A.
template <typename Scalar>
class Lu {
 public:
  explicit Lu(const DenseMatrix<Scalar>& A);

  /// log |det A|: −∞ for an exactly singular A, NaN when A has NaN entries.
  double log_abs_det() const;
  /// X with A X = B (B has A's rows). For a singular A the entries are not finite.
  DenseMatrix<Scalar> solve(const DenseMatrix<Scalar>& B) const;
  /// A⁻¹.
  DenseMatrix<Scalar> inverse() const;
  /// The reciprocal condition 1 / (‖A‖₁ ‖A⁻¹‖₁), computed from A⁻¹ (exact, not estimated);
  /// 0 for a singular A.
  double rcond() const;

 private:
  DenseMatrix<Scalar> lu_;  // L below the diagonal (unit diagonal), U on and above.
  double norm1_ = 0.0;      // ‖A‖₁.
  Eigen::Matrix<Eigen::Index, -1, 1> perm_;  // Row i of P A is row perm_(i) of A.
};

/// A = L Lᵀ for a symmetric positive definite A (its lower triangle is read).
class Cholesky {
 public:
  explicit Cholesky(const Eigen::MatrixXd& A);
  /// False when A is not (numerically) positive definite; solve() is then meaningless.
  bool positive_definite() const { return ok_; }
  /// X with A X = B.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

 private:
  Eigen::MatrixXd L_;
  bool ok_ = true;
};

extern template Qr<double> householder_qr(const DenseMatrix<double>&, Eigen::Index);
extern template Qr<std::complex<double>> householder_qr(const DenseMatrix<std::complex<double>>&,
                                                        Eigen::Index);
extern template class Lu<double>;
extern template class Lu<std::complex<double>>;

}  // namespace smc::linalg::detail
