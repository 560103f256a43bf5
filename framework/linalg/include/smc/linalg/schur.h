#pragma once
/// @file schur.h
/// Ordered complex Schur decomposition.

#include <Eigen/Core>
#include <functional>

namespace smc::linalg {

/// M = U S Uᴴ with S upper triangular and U unitary.
struct OrderedSchur {
  Eigen::MatrixXcd U;
  Eigen::MatrixXcd S;
  Eigen::Index selected = 0;  ///< Number of leading diagonal entries that satisfy the predicate.
};

/// Complex Schur form of M reordered by Givens swaps of adjacent diagonal entries (as LAPACK's
/// ZTREXC does) so that every eigenvalue with `select(λ)` true comes first.
/// @throws InvalidArgument for a non-square or non-finite M.
OrderedSchur ordered_schur(const Eigen::MatrixXd& M,
                           const std::function<bool(std::complex<double>)>& select);

/// Sorts eigenvalues by ascending real part, then descending imaginary part (a + bi before
/// a − bi), for reports and comparisons.
Eigen::VectorXcd sorted_by_real_part(const Eigen::VectorXcd& values);

}  // namespace smc::linalg
