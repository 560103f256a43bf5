#pragma once
// Independent references for the tests: Eigen's own eigen- and singular-value solvers, QR and
// LU factorizations, which share no code with smc's linalg (its real Schur, its SVD path). They
// are compiled once here instead of in every test file: each is among the costliest templates
// of the build.

#include <Eigen/Core>

namespace smc::test::ref {

/// Eigenvalues of a real square matrix (Eigen::EigenSolver, no eigenvectors).
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& M);

/// Eigenvalues and eigenvectors of a real square matrix (Eigen::EigenSolver): the same
/// eigenvalues as eigenvalues(M), in the same order, and the normalized eigenvector of each.
struct EigenDecomposition {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;
};
EigenDecomposition eigen_decomposition(const Eigen::MatrixXd& M);

/// Eigenvalues of a symmetric matrix in increasing order (Eigen::SelfAdjointEigenSolver; only
/// the lower triangle is read).
Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& S);

/// Eigenvalues of a Hermitian matrix in increasing order (Eigen::SelfAdjointEigenSolver on the
/// real form [Re −Im; Im Re], whose eigenvalues are H's, each twice).
Eigen::VectorXd hermitian_eigenvalues(const Eigen::MatrixXcd& H);

/// x with A x = b by Eigen's full-pivoting LU (for Kronecker-form oracles).
Eigen::VectorXd solve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

using MatrixXld = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using VectorXld = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

/// The same in long double.
VectorXld solve(const MatrixXld& A, const VectorXld& b);

/// Singular values in decreasing order (Eigen::JacobiSVD with its column-pivoting QR
/// preconditioner).
Eigen::VectorXd singular_values(const Eigen::MatrixXd& M);
/// The same of a complex matrix, from the real form [Re −Im; Im Re] (each value twice there).
Eigen::VectorXd singular_values(const Eigen::MatrixXcd& M);

/// The square orthogonal factor Q of M = Q R (Eigen::HouseholderQR), M.rows() × M.rows().
Eigen::MatrixXd orthogonal_factor(const Eigen::MatrixXd& M);

/// An orthonormal basis of range(M), M.rows() × rank(M) (Eigen::ColPivHouseholderQR).
Eigen::MatrixXd range_basis(const Eigen::MatrixXd& M);
/// The same of a complex matrix, the rank decided with the given relative threshold
/// (ColPivHouseholderQR::setThreshold).
Eigen::MatrixXcd range_basis(const Eigen::MatrixXcd& M, double threshold);

/// A basis of the null space of a complex matrix (Eigen::FullPivLU::kernel()).
Eigen::MatrixXcd kernel(const Eigen::MatrixXcd& M);

/// M⁻¹ by Eigen's partial-pivoting LU.
Eigen::MatrixXd inverse(const Eigen::MatrixXd& M);

/// e^M by a scaled Taylor series in long double and squaring (independent of linalg::expm).
Eigen::MatrixXd expm(const Eigen::MatrixXd& M);
/// The same in long double.
MatrixXld inverse(const MatrixXld& M);

/// det M by Eigen's partial-pivoting LU.
double determinant(const Eigen::MatrixXd& M);

/// X with A X = B by Eigen's full-pivoting LU, every column of B at once.
Eigen::MatrixXd solve_columns(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

/// Every right singular vector of M, V (M.cols() × M.cols(), Eigen::JacobiSVD).
Eigen::MatrixXd right_singular_vectors(const Eigen::MatrixXd& M);

/// The minimum-norm least-squares solution of M x = b (Eigen::JacobiSVD).
Eigen::VectorXd least_squares(const Eigen::MatrixXd& M, const Eigen::VectorXd& b);

}  // namespace smc::test::ref
