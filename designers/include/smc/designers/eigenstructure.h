#pragma once
/// @file eigenstructure.h
/// Sliding surface by eigenstructure assignment (Edwards & Spurgeon 1998, §4.2.3; the
/// toolbox's `dea`): the n − m sliding poles and, as nearly as the plant allows, their
/// eigenvectors.

#include <smc/core/surface_designer.h>
#include <Eigen/Core>

namespace smc {

/// The eigenstructure an EigenstructureDesigner assigned, in the regular form's q1
/// coordinates: (A11 − A12 K) V = V diag(poles), K V = W.
struct Eigenstructure {
  Eigen::MatrixXd K;       ///< m×(n−m), real.
  Eigen::VectorXcd poles;  ///< The n − m sliding poles, in the order requested.
  Eigen::MatrixXcd V;      ///< (n−m)×(n−m): column i is the assigned eigenvector of poles(i).
  Eigen::MatrixXcd W;      ///< m×(n−m): W = −K V.
  double max_distance = 0;  ///< max_i ‖v_i − v_i^d‖ / ‖v_i^d‖ (0: every vector achievable).
  double condition = 0;     ///< 2-norm condition number of the real form of V.
};

/// Assigns the sliding poles λ_i and eigenvectors of A11 − A12 K. For λ_i the achievable
/// eigenvectors are the v with [λ_i I − A11, A12] [v; w] = 0 for some w (then K v = w): v lies
/// in range(N_λ), the first n − m rows of a basis of that null space. The assigned v_i is the
/// orthogonal (least-squares) projection of the desired v_i^d onto range(N_λ), w_i the
/// matching part (minimum norm when rank A12 < m), and K = W V⁻¹. A complex pair λ, λ̄ is
/// assigned v and v̄, and K is real: K [Re v, Im v] = [Re w, Im w].
///
/// The desired vectors are the columns of an (n−m)×(n−m) real matrix, in the regular form's q1
/// coordinates (q = T x, q1 its first n − m entries), one column per pole in order; for a
/// complex pair (λ, λ̄, adjacent) the two columns are Re v^d and Im v^d of the vector wanted for
/// the first of the two, λ. Diagnostics: "max_pole_error", "max_projection_distance",
/// "eigenvector_condition", "max_eigen_residual".
class EigenstructureDesigner final : public SurfaceDesigner {
 public:
  /// @param poles the n − m sliding poles; a complex pole is followed by its conjugate.
  /// @param vectors (n−m)×(n−m) desired eigenvectors as described above.
  /// @throws ParameterError ("poles") for non-finite poles, a complex pole not followed by its
  ///         conjugate, or a pole not in the open left half plane; ("vectors") for non-finite
  ///         entries, a zero column, or a column count other than the number of poles.
  EigenstructureDesigner(Eigen::VectorXcd poles, Eigen::MatrixXd vectors);

  std::string name() const override { return "eigenstructure"; }

  /// The assignment itself (design() wraps its K in a Surface).
  /// @throws ParameterError ("poles") if there are not n − m poles; ("vectors") if the matrix
  ///         is not (n−m)×(n−m), or the assigned eigenvectors are linearly dependent (relative
  ///         1e-10: the desired vectors project onto dependent ones, choose others).
  /// @throws InvalidArgument if the regular form's blocks are inconsistent.
  Eigenstructure assign(const linalg::RegularForm& rf) const;

  /// @throws as assign().
  Surface design(const linalg::RegularForm& rf) const override;

  const Eigen::VectorXcd& poles() const { return poles_; }
  const Eigen::MatrixXd& vectors() const { return vectors_; }

 private:
  Eigen::VectorXcd poles_;
  Eigen::MatrixXd vectors_;
};

}  // namespace smc
