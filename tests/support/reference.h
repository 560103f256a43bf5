#pragma once
// Independent references for the tests: Eigen's own eigen- and singular-value solvers, which
// share no code with smc's linalg (its real Schur, its SVD path). They are compiled once here
// instead of in every test file: each is among the costliest templates of the build.

#include <Eigen/Core>

namespace smc::test::ref {

/// Eigenvalues of a real square matrix (Eigen::EigenSolver, no eigenvectors).
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& M);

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

}  // namespace smc::test::ref
