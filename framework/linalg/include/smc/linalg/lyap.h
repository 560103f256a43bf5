#pragma once
/// @file lyap.h
/// Lyapunov and Sylvester equations by Bartels-Stewart on complex Schur forms.

#include <Eigen/Core>

namespace smc::linalg {

/// Solves A X + X Aᵀ + Q = 0 (MATLAB's and python-control's `lyap` convention).
/// For the paper's P1 Λ3* + Λ3*ᵀ P1 + I = 0 call lyap(Λ3*ᵀ, I).
/// @throws InvalidArgument for sizes or non-finite entries.
/// @throws DesignError when A and −A share an eigenvalue (λi + λj = 0): no unique solution.
Eigen::MatrixXd lyap(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

/// Solves A X + X B = C.
/// @throws InvalidArgument for sizes or non-finite entries.
/// @throws DesignError when A and −B share an eigenvalue.
Eigen::MatrixXd sylvester(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                          const Eigen::MatrixXd& C);

/// ‖A X + X Aᵀ + Q‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F).
/// @throws InvalidArgument unless A is square and finite and Q and X are of its size.
double lyap_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& X);

}  // namespace smc::linalg
