#include "support/reference.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>

namespace smc::test::ref {

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& M) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues();
}

EigenDecomposition eigen_decomposition(const Eigen::MatrixXd& M) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(M);
  return {es.eigenvalues(), es.eigenvectors()};
}

Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& S) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues();
}

namespace {

// The real form [Re −Im; Im Re] of a complex matrix: its eigenvalues (Hermitian H) and singular
// values are those of the complex matrix, each twice. The real solvers serve both, and the
// complex ones are not compiled (tens of seconds a build).
Eigen::MatrixXd real_form(const Eigen::MatrixXcd& M) {
  const Eigen::Index r = M.rows(), c = M.cols();
  Eigen::MatrixXd R(2 * r, 2 * c);
  R << M.real(), -M.imag(), M.imag(), M.real();
  return R;
}

// Every other entry of a sorted vector whose entries come in equal pairs.
Eigen::VectorXd one_of_each_pair(const Eigen::VectorXd& v) {
  Eigen::VectorXd out(v.size() / 2);
  for (Eigen::Index i = 0; i < out.size(); ++i) out(i) = v(2 * i);
  return out;
}

}  // namespace

Eigen::VectorXd hermitian_eigenvalues(const Eigen::MatrixXcd& H) {
  return one_of_each_pair(symmetric_eigenvalues(real_form(H)));
}

Eigen::VectorXd solve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  return A.fullPivLu().solve(b);
}

VectorXld solve(const MatrixXld& A, const VectorXld& b) {
  return A.fullPivLu().solve(b);
}

Eigen::VectorXd singular_values(const Eigen::MatrixXd& M) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues();
}

Eigen::VectorXd singular_values(const Eigen::MatrixXcd& M) {
  // min(2r, 2c) values of the real form: each of the min(r, c) complex ones twice.
  return one_of_each_pair(singular_values(real_form(M)));
}

Eigen::MatrixXd orthogonal_factor(const Eigen::MatrixXd& M) {
  return Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ();
}

Eigen::MatrixXd range_basis(const Eigen::MatrixXd& M) {
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(M);
  const Eigen::Index n = M.rows();
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  return Q.leftCols(qr.rank());
}

Eigen::MatrixXcd range_basis(const Eigen::MatrixXcd& M, double threshold) {
  Eigen::ColPivHouseholderQR<Eigen::MatrixXcd> qr(M);
  qr.setThreshold(threshold);
  return Eigen::MatrixXcd(qr.householderQ()).leftCols(qr.rank());
}

Eigen::MatrixXcd kernel(const Eigen::MatrixXcd& M) {
  return Eigen::FullPivLU<Eigen::MatrixXcd>(M).kernel();
}

Eigen::MatrixXd inverse(const Eigen::MatrixXd& M) {
  return M.partialPivLu().inverse();
}

MatrixXld inverse(const MatrixXld& M) {
  return M.partialPivLu().inverse();
}

double determinant(const Eigen::MatrixXd& M) {
  return M.partialPivLu().determinant();
}

Eigen::MatrixXd solve_columns(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return A.fullPivLu().solve(B);
}

Eigen::MatrixXd right_singular_vectors(const Eigen::MatrixXd& M) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(M, Eigen::ComputeFullV).matrixV();
}

Eigen::VectorXd least_squares(const Eigen::MatrixXd& M, const Eigen::VectorXd& b) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(M, Eigen::ComputeThinU | Eigen::ComputeThinV).solve(b);
}

// Taylor series in long double after scaling by 2^-s to ‖M‖₁ ≤ 1/2, then s squarings: a
// method of its own, slower and simpler than linalg::expm's Padé (30 terms leave 2^-30/30!).
Eigen::MatrixXd expm(const Eigen::MatrixXd& M) {
  const long double norm = M.cwiseAbs().colwise().sum().maxCoeff();
  const int s = norm > 0.5L ? static_cast<int>(std::ceil(std::log2(norm / 0.5L))) : 0;
  const MatrixXld A = M.cast<long double>() / std::ldexp(1.0L, s);
  MatrixXld term = MatrixXld::Identity(M.rows(), M.cols()), sum = term;
  for (int k = 1; k <= 30; ++k) {
    term = (term * A / static_cast<long double>(k)).eval();
    sum += term;
  }
  for (int i = 0; i < s; ++i) sum = (sum * sum).eval();
  return sum.cast<double>();
}

}  // namespace smc::test::ref
