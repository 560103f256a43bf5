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

/// Singular values in decreasing order (Eigen::JacobiSVD with its column-pivoting QR
/// preconditioner).
Eigen::VectorXd singular_values(const Eigen::MatrixXd& M);
Eigen::VectorXd singular_values(const Eigen::MatrixXcd& M);

}  // namespace smc::test::ref
