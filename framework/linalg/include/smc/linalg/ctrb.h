#pragma once
/// @file ctrb.h
/// Controllability: the Kalman matrix and the PBH test.

#include <Eigen/Core>
#include <complex>
#include <vector>

namespace smc::linalg {

/// [B, AB, …, A^(n−1)B]. Ill-conditioned for large n: use uncontrollable_modes() to decide.
Eigen::MatrixXd ctrb(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

/// Eigenvalues λ of A with rank [A − λI, B] < n by the PBH test (smallest singular value of
/// [A − λI, B] below tol·‖[A B]‖, default tol = 1e-10), each distinct mode once. Empty when
/// (A, B) is controllable. Defective (Jordan) modes split by about ε^(1/k) and may be missed.
/// @throws InvalidArgument for sizes or non-finite entries.
std::vector<std::complex<double>> uncontrollable_modes(const Eigen::MatrixXd& A,
                                                       const Eigen::MatrixXd& B,
                                                       double tol = 1e-10);

/// True when every mode is controllable.
bool is_controllable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol = 1e-10);

/// True when every mode with Re λ >= 0 is controllable.
bool is_stabilizable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol = 1e-10);

}  // namespace smc::linalg
