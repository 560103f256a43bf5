#pragma once
/// @file svd.h
/// Singular value decomposition of small dense matrices: the one place that instantiates an
/// Eigen SVD. One-sided Jacobi (Eigen's JacobiSVD, accurate to a few ε·σmax) on a square
/// matrix: a tall or wide input is first reduced to its square triangular factor by a
/// Householder QR, which keeps the singular values and rotates the singular vectors.

#include <Eigen/Core>

namespace smc::linalg {

/// The thin SVD M = U diag(S) Vᵀ of an r×c matrix: U is r×k, V is c×k with orthonormal
/// columns, S holds the k = min(r, c) singular values in decreasing order.
struct Svd {
  Eigen::MatrixXd U;
  Eigen::VectorXd S;
  Eigen::MatrixXd V;
};

/// The thin SVD of M (empty factors for an empty M).
/// @throws InvalidArgument for non-finite entries.
Svd svd(const Eigen::MatrixXd& M);

/// The min(rows, cols) singular values of M, in decreasing order.
/// @throws InvalidArgument for non-finite entries.
Eigen::VectorXd singular_values(const Eigen::MatrixXd& M);

/// The singular values of a complex matrix, in decreasing order.
/// @throws InvalidArgument for non-finite entries.
Eigen::VectorXd singular_values(const Eigen::MatrixXcd& M);

}  // namespace smc::linalg
