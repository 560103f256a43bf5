#include <smc/base/error.h>
#include <smc/linalg/schur_reorder.h>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "small_dense.h"

namespace smc::linalg {

namespace {

using Eigen::Index;
using Complex = std::complex<double>;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kSafeMin = std::numeric_limits<double>::min();

// Two 1×1 blocks: the rotation taking [T(j, j+1); t22 − t11] (an eigenvector of the block for
// t22) to the first column.
void swap_scalars(Eigen::MatrixXd& T, Eigen::MatrixXd& Q, Index j) {
  const Index n = T.rows();
  const double t11 = T(j, j);
  const double t22 = T(j + 1, j + 1);
  const double f = T(j, j + 1);
  const double g = t22 - t11;
  if (g == 0.0) return;  // equal eigenvalues: the swap is the identity
  const double r = std::hypot(f, g);
  const detail::Rotation rot{f / r, g / r};
  detail::rotate_rows(T, j, j + 2, n, rot);
  detail::rotate_cols(T, j, 0, j, rot);
  detail::rotate_cols(Q, j, 0, Q.rows(), rot);
  T(j, j) = t22;
  T(j + 1, j + 1) = t11;  // T(j, j+1) is unchanged by the exact rotation
}

// Solves the m×m system K x = b (m ≤ 4) by Gaussian elimination with complete pivoting; pivots
// below `tiny` are replaced by it (the solution then belongs to a nearby system, which the
// stability test of the swap judges).
Eigen::Vector4d solve_complete_pivoting(Eigen::Matrix4d K, Eigen::Vector4d b, int m, double tiny) {
  int col_of[4] = {0, 1, 2, 3};
  for (int k = 0; k < m; ++k) {
    int pr = k, pc = k;
    for (int c = k; c < m; ++c) {
      for (int r = k; r < m; ++r) {
        if (std::abs(K(r, c)) > std::abs(K(pr, pc))) {
          pr = r;
          pc = c;
        }
      }
    }
    K.row(k).swap(K.row(pr));
    std::swap(b(k), b(pr));
    K.col(k).swap(K.col(pc));
    std::swap(col_of[k], col_of[pc]);
    if (std::abs(K(k, k)) < tiny) K(k, k) = tiny;
    for (int r = k + 1; r < m; ++r) {
      const double f = K(r, k) / K(k, k);
      for (int c = k + 1; c < m; ++c) K(r, c) -= f * K(k, c);
      b(r) -= f * b(k);
    }
  }
  Eigen::Vector4d y = Eigen::Vector4d::Zero();
  for (int k = m - 1; k >= 0; --k) {
    double s = b(k);
    for (int c = k + 1; c < m; ++c) s -= K(k, c) * y(c);
    y(k) = s / K(k, k);
  }
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  for (int k = 0; k < m; ++k) x(col_of[k]) = y(k);
  return x;
}

// Orthogonal U (p×p in the leading corner, identity elsewhere) whose first n2 columns span the
// invariant subspace [−X; I] of D = [T11 T12; 0 T22] for T22, where T11 X − X T22 = T12.
Eigen::Matrix4d swapping_basis(const Eigen::Matrix4d& D, int n1, int n2, double tiny) {
  const int p = n1 + n2;
  const int m = n1 * n2;
  // Kronecker form of T11 X − X T22 with X column-major: unknown X(r, c) is entry r + c n1.
  Eigen::Matrix4d K = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (int c = 0; c < n2; ++c) {
    for (int r = 0; r < n1; ++r) {
      const int row = r + c * n1;
      rhs(row) = D(r, n1 + c);
      for (int k = 0; k < n1; ++k) K(row, k + c * n1) += D(r, k);
      for (int k = 0; k < n2; ++k) K(row, r + k * n1) -= D(n1 + k, n1 + c);
    }
  }
  const Eigen::Vector4d x = solve_complete_pivoting(K, rhs, m, tiny);
  Eigen::Matrix<double, 4, 2> W = Eigen::Matrix<double, 4, 2>::Zero();
  for (int c = 0; c < n2; ++c) {
    for (int r = 0; r < n1; ++r) W(r, c) = -x(r + c * n1);
    W(n1 + c, c) = 1.0;
  }
  // Householder QR of W: U = P0 P1, Uᵀ W = [R; 0].
  Eigen::Matrix4d U = Eigen::Matrix4d::Identity();
  for (int c = 0; c < n2; ++c) {
    const int len = p - c;
    double v[4];
    for (int i = 0; i < len; ++i) v[i] = W(c + i, c);
    const double tau = detail::make_reflector(v, len);
    if (tau == 0.0) continue;
    v[0] = 1.0;
    for (int cc = c + 1; cc < n2; ++cc) {
      double s = 0.0;
      for (int i = 0; i < len; ++i) s += v[i] * W(c + i, cc);
      for (int i = 0; i < len; ++i) W(c + i, cc) -= tau * s * v[i];
    }
    for (int r = 0; r < p; ++r) {
      double s = 0.0;
      for (int i = 0; i < len; ++i) s += U(r, c + i) * v[i];
      for (int i = 0; i < len; ++i) U(r, c + i) -= tau * s * v[i];
    }
  }
  return U;
}

// Rows [j, j+P) of T right of the block ← Uᵀ × them; columns [j, j+P) of T above the block and
// of Q ← them × U. P (3 or 4) is a template parameter so the P×P products unroll.
template <int P>
void apply_basis(Eigen::MatrixXd& T, Eigen::MatrixXd& Q, Index j, const Eigen::Matrix4d& U) {
  const Index n = T.rows();
  double y[P];
  for (Index c = j + P; c < n; ++c) {
    double* x = &T(j, c);
    for (int a = 0; a < P; ++a) {
      double s = 0.0;
      for (int b = 0; b < P; ++b) s += U(b, a) * x[b];
      y[a] = s;
    }
    for (int a = 0; a < P; ++a) x[a] = y[a];
  }
  const auto right = [&](Eigen::MatrixXd& M, Index rows) {
    double* col[P];
    for (int a = 0; a < P; ++a) col[a] = M.col(j + a).data();
    for (Index r = 0; r < rows; ++r) {
      double x[P];
      for (int b = 0; b < P; ++b) x[b] = col[b][r];
      for (int a = 0; a < P; ++a) {
        double s = 0.0;
        for (int b = 0; b < P; ++b) s += x[b] * U(b, a);
        col[a][r] = s;
      }
    }
  };
  right(T, j);
  right(Q, Q.rows());
}

}  // namespace

bool swap_schur_blocks(Eigen::MatrixXd& T, Eigen::MatrixXd& Q, Index j, int n1, int n2) {
  const Index n = T.rows();
  if (T.cols() != n || Q.cols() != n) {
    throw InvalidArgument("swap_schur_blocks: T must be square and Q must have its column count");
  }
  if (n1 < 1 || n1 > 2 || n2 < 1 || n2 > 2 || j < 0 || j + n1 + n2 > n) {
    throw InvalidArgument("swap_schur_blocks: blocks of sizes " + std::to_string(n1) + " and " +
                          std::to_string(n2) + " at row " + std::to_string(j) + " do not fit a " +
                          std::to_string(n) + "x" + std::to_string(n) + " matrix");
  }
  if (n1 == 1 && n2 == 1) {
    swap_scalars(T, Q, j);
    return true;
  }
  const int p = n1 + n2;
  Eigen::Matrix4d D = Eigen::Matrix4d::Zero();
  D.topLeftCorner(p, p) = T.block(j, j, p, p);
  const double d_norm = D.cwiseAbs().maxCoeff();
  const double thresh = std::max(10.0 * kEps * d_norm, kSafeMin / kEps);
  const double tiny = std::max(kEps * d_norm, kSafeMin / kEps);
  const Eigen::Matrix4d U = swapping_basis(D, n1, n2, tiny);

  // Provisional swap of the p×p block. Zeroing the coupling block is a backward error of its
  // size (U is orthogonal by construction); a moved 1×1 block must keep its eigenvalue.
  Eigen::Matrix4d swapped = U.transpose() * D * U;
  double error = swapped.block(n2, 0, n1, n2).cwiseAbs().maxCoeff();
  if (n2 == 1) error = std::max(error, std::abs(swapped(0, 0) - D(n1, n1)));
  if (n1 == 1) error = std::max(error, std::abs(swapped(p - 1, p - 1) - D(0, 0)));
  if (!(error <= thresh)) return false;
  swapped.block(n2, 0, n1, n2).setZero();
  if (n2 == 1) swapped(0, 0) = D(n1, n1);
  if (n1 == 1) swapped(p - 1, p - 1) = D(0, 0);

  if (p == 3) {
    apply_basis<3>(T, Q, j, U);
  } else {
    apply_basis<4>(T, Q, j, U);
  }
  T.block(j, j, p, p) = swapped.topLeftCorner(p, p);
  if (n2 == 2) detail::standardize_block(T, &Q, j, 0, n);
  if (n1 == 2) detail::standardize_block(T, &Q, j + n2, 0, n);
  return true;
}

std::optional<Index> reorder_real_schur(Eigen::MatrixXd& T, Eigen::MatrixXd& Q,
                                        const std::function<bool(Complex)>& select) {
  const Index n = T.rows();
  if (T.cols() != n || Q.cols() != n) {
    throw InvalidArgument("reorder_real_schur: T must be square and Q must have its column count");
  }
  const auto block_size = [&](Index k) -> int { return k + 1 < n && T(k + 1, k) != 0.0 ? 2 : 1; };
  const auto is_selected = [&](Index k, int size) {
    if (size == 1) return select(Complex(T(k, k), 0.0));
    const double im = std::sqrt(std::abs(T(k, k + 1))) * std::sqrt(std::abs(T(k + 1, k)));
    const bool upper = select(Complex(T(k, k), im));
    if (upper != select(Complex(T(k, k), -im))) {
      throw InvalidArgument(
          "reorder_real_schur: the predicate separates a complex conjugate pair, which a real "
          "Schur form keeps in one 2x2 block; use ordered_schur for a complex ordering");
    }
    return upper;
  };

  Index placed = 0;  // blocks [0, placed) are selected
  Index k = 0;       // blocks [placed, k) are not
  while (k < n) {
    const int size = block_size(k);
    if (!is_selected(k, size)) {
      k += size;
      continue;
    }
    Index j = k;
    bool split = false;
    while (j > placed) {
      const int prev = j >= 2 && T(j - 1, j - 2) != 0.0 ? 2 : 1;
      if (!swap_schur_blocks(T, Q, j - prev, prev, size)) return std::nullopt;
      j -= prev;
      if (block_size(j) != size || block_size(j + size) != prev) {
        split = true;  // a 2×2 block turned out to hold two real eigenvalues
        break;
      }
    }
    if (split) {
      k = placed;  // rescan: the blocks before `placed` are still selected
      continue;
    }
    placed += size;
    k += size;
  }
  return placed;
}

}  // namespace smc::linalg
