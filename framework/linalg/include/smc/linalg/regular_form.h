#pragma once
/// @file regular_form.h
/// The regular form of (A, B): an orthogonal change of coordinates q = T x with T B = [0; B2].

#include <Eigen/Core>

namespace smc::linalg {

/// (A, B) in regular form. With q = T x, q = [q1; q2] (n-m and m entries):
/// q̇1 = A11 q1 + A12 q2, q̇2 = A21 q1 + A22 q2 + B2 u.
struct RegularForm {
  Eigen::MatrixXd T;    ///< n×n orthogonal; T B = [0; B2].
  Eigen::MatrixXd A11;  ///< (n-m)×(n-m)
  Eigen::MatrixXd A12;  ///< (n-m)×m
  Eigen::MatrixXd A21;  ///< m×(n-m)
  Eigen::MatrixXd A22;  ///< m×m
  Eigen::MatrixXd B2;   ///< m×m, nonsingular (upper triangular)

  Eigen::Index n() const { return T.rows(); }
  Eigen::Index m() const { return B2.rows(); }
};

/// Householder QR of B: B = Q [R; 0], T = [Q2ᵀ; Q1ᵀ] so that the range of B comes last and
/// B2 = R. `rank_tol` is relative to the largest |R_ii| (default n·ε·100).
/// @throws InvalidArgument if sizes disagree, entries are not finite, m >= n, or B has rank
///         below m (the message gives the singular values of B).
RegularForm regular_form(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                         double rank_tol = -1.0);

}  // namespace smc::linalg
