#pragma once
/// @file svd.h
/// Singular value decomposition of dense matrices: the one place that instantiates an Eigen
/// SVD (they are the costliest templates to compile). A tall or wide input is first reduced to
/// its square triangular factor by a Householder QR (same singular values); up to order 16 the
/// factor goes to one-sided Jacobi, above it to divide and conquer. Both are backward stable:
/// singular values accurate to a small multiple of ε·σmax.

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
