#pragma once
/// @file balance.h
/// Diagonal balancing of a square matrix (the scaling step of LAPACK's xGEBAL).

#include <Eigen/Core>

namespace smc::linalg {

/// Replaces M by D⁻¹ M D with D = diag(d), d a vector of powers of 2 (so the similarity is exact
/// in floating point unless entries underflow), chosen iteratively (Parlett-Reinsch) so that
/// the off-diagonal 1-norms of each row and the matching column of the result are within a
/// factor of 4 of each other (unless |log2 d_i| would exceed 500). Eigenvalues are unchanged; those
/// of a badly scaled matrix, and its invariant subspaces (through D times those of the balanced
/// matrix), are computed more accurately from the balanced one. Rows or columns that are zero
/// apart from the diagonal are left alone. Returns d.
/// @throws InvalidArgument for a non-square or non-finite M.
Eigen::VectorXd balance(Eigen::MatrixXd& M);

}  // namespace smc::linalg
