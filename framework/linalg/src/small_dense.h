#pragma once
// Internal kernels of the small dense eigenvalue routines (real_schur.cc, schur_reorder.cc):
// Householder reflectors of short vectors, plane rotations, and the standard form of 2×2
// blocks of a real Schur form. Not installed; the public API is real_schur.h.

#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace smc::linalg::detail {

/// Plane rotation G = [c −s; s c]. rotate_rows applies Gᵀ from the left, rotate_cols applies G
/// from the right, so that T ← Gᵀ T G and Q ← Q G keep M = Q T Qᵀ.
struct Rotation {
  double c = 1.0;
  double s = 0.0;
};

/// ‖x[0..k)‖ with scaling, for make_reflector() when the plain sum of squares could over- or
/// underflow; 0 when x[1..k) is zero (whatever x[0]).
double reflector_norm_scaled(const double* x, Eigen::Index k);

/// Reflector P = I − τ v vᵀ with v(0) = 1 and P x = β e₀ for the k entries x[0..k).
/// On return x[0] = β and x[1..k) holds v(1..k). Returns τ ∈ [1, 2], or 0 when x(1..k) is
/// zero (P = I, x unchanged). Safe against overflow and underflow of the norm. Inline: the
/// QR sweeps call it for every 3-vector of the bulge.
inline double make_reflector(double* x, Eigen::Index k) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  // Sums of squares within (kSmall, kLarge) are accurate without scaling.
  constexpr double kSmall = std::numeric_limits<double>::min() / kEps;
  constexpr double kLarge = std::numeric_limits<double>::max() * kEps;
  if (k <= 1) return 0.0;
  const double alpha = x[0];
  double squares = 0.0;
  for (Eigen::Index i = 1; i < k; ++i) squares += x[i] * x[i];
  const double total = squares + alpha * alpha;
  double norm;
  if (squares > kSmall && total < kLarge) {
    norm = std::sqrt(total);
  } else {
    norm = reflector_norm_scaled(x, k);
    if (norm == 0.0) return 0.0;
  }
  const double beta = -std::copysign(norm, alpha);
  const double tau = (beta - alpha) / beta;
  const double scale = 1.0 / (alpha - beta);  // |alpha − beta| = |alpha| + |beta| > 0
  for (Eigen::Index i = 1; i < k; ++i) x[i] *= scale;
  x[0] = beta;
  return tau;
}

/// Rows r and r+1 of M, columns [c0, c1): (row r, row r+1) ← (c·row r + s·row r+1,
/// c·row r+1 − s·row r).
void rotate_rows(Eigen::MatrixXd& M, Eigen::Index r, Eigen::Index c0, Eigen::Index c1, Rotation g);

/// Columns k and k+1 of M, rows [r0, r1): (col k, col k+1) ← (c·col k + s·col k+1,
/// c·col k+1 − s·col k).
void rotate_cols(Eigen::MatrixXd& M, Eigen::Index k, Eigen::Index r0, Eigen::Index r1, Rotation g);

/// Standard form of the 2×2 block [a b; c d] (the convention of LAPACK's xLANV2): on return
/// either c = 0 (two real eigenvalues a and d) or a = d and b·c < 0 (eigenvalues a ± √(−bc) i).
/// Returns the rotation G with [a b; c d]_new = Gᵀ [a b; c d]_old G.
Rotation standardize_2x2(double& a, double& b, double& c, double& d);

/// Standardizes the 2×2 diagonal block of the quasi-triangular T at (k, k) and applies the same
/// rotation to the rest of T (rows k, k+1 right of the block up to column `col_end`, columns
/// k, k+1 above it from row `row_begin`) and to the columns k, k+1 of Q when Q is not null.
void standardize_block(Eigen::MatrixXd& T, Eigen::MatrixXd* Q, Eigen::Index k,
                       Eigen::Index row_begin, Eigen::Index col_end);

}  // namespace smc::linalg::detail
