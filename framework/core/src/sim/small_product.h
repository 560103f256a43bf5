#pragma once
// Products of a controller's small gain matrices with vectors, at every control sample.
// Internal to the simulator.

#include <Eigen/Core>

namespace smc::detail {

/// y[0..B) = A[0..B, :] [v; w], or y += that when `accumulate`, for the B rows of a column-major
/// block whose columns are `lda` apart: v's nv entries multiply its first columns, w's nw entries
/// the next. Each entry is summed over the columns in order from zero (the rounding of a
/// row-by-row sum); the B rows of a column are updated together, in packets.
/// The column is an Eigen packet: with plain arrays GCC vectorized over pairs of columns
/// instead, and its 16-byte loads of v, whose entries the caller has just stored one by one,
/// missed store forwarding.
template <int B>
inline void multiply_rows(const double* a, Eigen::Index lda, const double* v, Eigen::Index nv,
                          const double* w, Eigen::Index nw, double* y, bool accumulate) {
  using Column = Eigen::Matrix<double, B, 1>;
  Column c = Column::Zero();
  for (Eigen::Index j = 0; j < nv; ++j, a += lda) c += Eigen::Map<const Column>(a) * v[j];
  for (Eigen::Index j = 0; j < nw; ++j, a += lda) c += Eigen::Map<const Column>(a) * w[j];
  Eigen::Map<Column> out(y);
  if (accumulate) {
    out += c;
  } else {
    out = c;
  }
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
