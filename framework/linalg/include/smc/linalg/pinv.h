#pragma once
/// @file pinv.h
/// Moore-Penrose pseudo-inverse.

#include <Eigen/Core>

namespace smc::linalg {

/// Pseudo-inverse by SVD; singular values below rtol·σmax count as zero
/// (default max(rows, cols)·ε).
/// @throws InvalidArgument for non-finite entries.
Eigen::MatrixXd pinv(const Eigen::MatrixXd& M, double rtol = -1.0);

/// Numerical rank with the same threshold as pinv().
Eigen::Index rank(const Eigen::MatrixXd& M, double rtol = -1.0);

}  // namespace smc::linalg
