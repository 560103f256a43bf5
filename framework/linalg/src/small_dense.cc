#include "small_dense.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace smc::linalg::detail {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

double sign_of(double x) {
  return std::copysign(1.0, x);
}

}  // namespace

double reflector_norm_scaled(const double* x, Eigen::Index k) {
  double biggest = 0.0;
  for (Eigen::Index i = 1; i < k; ++i) biggest = std::max(biggest, std::abs(x[i]));
  if (biggest == 0.0) return 0.0;
  double scaled = 0.0;
  for (Eigen::Index i = 1; i < k; ++i) scaled += (x[i] / biggest) * (x[i] / biggest);
  return std::hypot(x[0], biggest * std::sqrt(scaled));
}

void rotate_rows(Eigen::MatrixXd& M, Eigen::Index r, Eigen::Index c0, Eigen::Index c1, Rotation g) {
  for (Eigen::Index j = c0; j < c1; ++j) {
    const double x = M(r, j);
    const double y = M(r + 1, j);
    M(r, j) = g.c * x + g.s * y;
    M(r + 1, j) = g.c * y - g.s * x;
  }
}

void rotate_cols(Eigen::MatrixXd& M, Eigen::Index k, Eigen::Index r0, Eigen::Index r1, Rotation g) {
  double* x = M.col(k).data();
  double* y = M.col(k + 1).data();
  for (Eigen::Index i = r0; i < r1; ++i) {
    const double xi = x[i];
    const double yi = y[i];
    x[i] = g.c * xi + g.s * yi;
    y[i] = g.c * yi - g.s * xi;
  }
}

Rotation standardize_2x2(double& a, double& b, double& c, double& d) {
  Rotation g;
  if (c == 0.0) return g;
  if (b == 0.0) {
    // Swap the two diagonal entries: G = [0 −1; 1 0].
    g = {0.0, 1.0};
    std::swap(a, d);
    b = -c;
    c = 0.0;
    return g;
  }
  if (a - d == 0.0 && sign_of(b) != sign_of(c)) return g;  // already standard, complex pair

  const double diff = a - d;
  const double p = 0.5 * diff;
  const double bc_max = std::max(std::abs(b), std::abs(c));
  const double bc_min = std::min(std::abs(b), std::abs(c)) * sign_of(b) * sign_of(c);
  const double scale = std::max(std::abs(p), bc_max);
  const double z = p / scale * p + bc_max / scale * bc_min;  // (p² + bc) / scale
  if (z >= 4.0 * kEps) {
    // Two real eigenvalues, well apart: rotate an eigenvector into the first column.
    const double w = p + std::copysign(std::sqrt(scale) * std::sqrt(z), p);
    a = d + w;
    d -= bc_max / w * bc_min;
    const double tau = std::hypot(c, w);
    g = {w / tau, c / tau};
    b -= c;
    c = 0.0;
    return g;
  }

  // Complex or nearly equal real eigenvalues: first equalize the diagonal.
  const double sigma = b + c;
  const double tau = std::hypot(sigma, diff);
  g.c = std::sqrt(0.5 * (1.0 + std::abs(sigma) / tau));
  g.s = -(p / (tau * g.c)) * sign_of(sigma);
  // [aa bb; cc dd] = [a b; c d] G, then Gᵀ [aa bb; cc dd].
  const double aa = a * g.c + b * g.s;
  const double bb = -a * g.s + b * g.c;
  const double cc = c * g.c + d * g.s;
  const double dd = -c * g.s + d * g.c;
  b = bb * g.c + dd * g.s;
  c = -aa * g.s + cc * g.c;
  const double mid = 0.5 * ((aa * g.c + cc * g.s) + (-bb * g.s + dd * g.c));
  a = mid;
  d = mid;
  if (c == 0.0) return g;
  if (b == 0.0) {
    // Upper triangular after a swap of the diagonal (equal) entries.
    b = -c;
    c = 0.0;
    g = {-g.s, g.c};
    return g;
  }
  if (sign_of(b) == sign_of(c)) {
    // Real eigenvalues mid ± √(bc): one more rotation makes the block upper triangular.
    const double sqrt_b = std::sqrt(std::abs(b));
    const double sqrt_c = std::sqrt(std::abs(c));
    const double root = std::copysign(sqrt_b * sqrt_c, c);
    const double norm = 1.0 / std::sqrt(std::abs(b + c));
    a = mid + root;
    d = mid - root;
    b -= c;
    c = 0.0;
    const double c1 = sqrt_b * norm;
    const double s1 = sqrt_c * norm;
    g = {g.c * c1 - g.s * s1, g.c * s1 + g.s * c1};
  }
  return g;
}

void standardize_block(Eigen::MatrixXd& T, Eigen::MatrixXd* Q, Eigen::Index k,
                       Eigen::Index row_begin, Eigen::Index col_end) {
  const Rotation g = standardize_2x2(T(k, k), T(k, k + 1), T(k + 1, k), T(k + 1, k + 1));
  if (col_end > k + 2) rotate_rows(T, k, k + 2, col_end, g);
  if (k > row_begin) rotate_cols(T, k, row_begin, k, g);
  if (Q != nullptr) rotate_cols(*Q, k, 0, Q->rows(), g);
}

}  // namespace smc::linalg::detail
