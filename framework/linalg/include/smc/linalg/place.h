#pragma once
/// @file place.h
/// Pole placement: K such that eig(A − B K) are the requested poles.

#include <Eigen/Core>

namespace smc::linalg {

/// Options of place().
struct PlaceOptions {
  int max_iterations = 30;  ///< Sweeps of the robust eigenvector update (multi-input).
  double rtol = 1e-3;       ///< Stop when the relative change of |det X| falls below this.
};

/// Result of place().
struct PlaceResult {
  Eigen::MatrixXd K;                   ///< m×n gain, A − B K has the requested poles.
  Eigen::VectorXcd requested_poles;    ///< As given (near-pairs made exactly conjugate), sorted.
  Eigen::VectorXcd achieved_poles;     ///< eig(A − B K), matched to requested_poles.
  double max_pole_error = 0.0;         ///< max |achieved − requested| / max(1, |requested|).
  double eigenvector_condition = 0.0;  ///< cond₂ of the closed-loop eigenvector matrix.
  int iterations = 0;                  ///< Sweeps performed (0 for a single input).
};

/// Robust pole placement (Kautz-Nichols-Van Dooren method 0 with conjugate-pair handling as in
/// Tits-Yang) for rank B ≥ 2; the unique gain for a single input. Complex poles must come in
/// conjugate pairs. A pole may repeat at most rank(B) times.
/// @throws InvalidArgument for sizes, non-finite entries, unpaired complex poles, a wrong
///         number of poles, or multiplicity above rank(B).
/// @throws DesignError when (A, B) is not controllable (naming the uncontrollable modes) or
///         the achieved poles miss the requested ones by more than 1e-6 relative.
PlaceResult place(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::VectorXcd& poles,
                  const PlaceOptions& options = {});

}  // namespace smc::linalg
