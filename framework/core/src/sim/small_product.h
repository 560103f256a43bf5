#pragma once
// Products of a controller's small gain matrices with vectors, at every control sample.
// Internal to the simulator.

#include <Eigen/Core>

namespace smc::detail {

/// y[0..B) = A[0..B, :] [v; w], or y += that when `accumulate`, for the B rows of a column-major
/// block whose columns are `lda` apart: v's nv entries multiply its first columns, w's nw entries
/// the next. Each entry is summed over the columns in order from zero (the rounding of a
/// row-by-row sum); the B rows of a column are updated together, in packets.
template <int B>
inline void multiply_rows(const double* a, Eigen::Index lda, const double* v, Eigen::Index nv,
                          const double* w, Eigen::Index nw, double* y, bool accumulate) {
  double c[B] = {};
  for (Eigen::Index j = 0; j < nv; ++j, a += lda) {
    const double vj = v[j];
    for (int i = 0; i < B; ++i) c[i] += a[i] * vj;
  }
  for (Eigen::Index j = 0; j < nw; ++j, a += lda) {
    const double wj = w[j];
    for (int i = 0; i < B; ++i) c[i] += a[i] * wj;
  }
  for (int i = 0; i < B; ++i) y[i] = accumulate ? y[i] + c[i] : c[i];
}

/// y = A [v; w], or y += that when `accumulate`, for a column-major A of nv + nw columns; v, w
/// and y must not overlap. Rows go in blocks of four, so a gain of any size runs on the
/// fixed-size kernels above.
inline void multiply(const Eigen::MatrixXd& A, const double* v, Eigen::Index nv, const double* w,
                     Eigen::Index nw, double* y, bool accumulate = false) {
  const Eigen::Index rows = A.rows();
  const double* a = A.data();
  Eigen::Index i = 0;
  for (; i + 4 <= rows; i += 4) multiply_rows<4>(a + i, rows, v, nv, w, nw, y + i, accumulate);
  switch (rows - i) {
    case 3:
      multiply_rows<3>(a + i, rows, v, nv, w, nw, y + i, accumulate);
      break;
    case 2:
      multiply_rows<2>(a + i, rows, v, nv, w, nw, y + i, accumulate);
      break;
    case 1:
      multiply_rows<1>(a + i, rows, v, nv, w, nw, y + i, accumulate);
      break;
    default:
      break;
  }
}

/// y = A v, or y += A v when `accumulate`.
inline void multiply(const Eigen::MatrixXd& A, const double* v, double* y,
                     bool accumulate = false) {
  multiply(A, v, A.cols(), nullptr, 0, y, accumulate);
}

}  // namespace smc::detail
