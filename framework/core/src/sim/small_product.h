#pragma once
// Products of a controller's small gain matrices with vectors, at every control sample.
// Internal to the simulator.

#include <Eigen/Core>

namespace smc::detail {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// y = A v, or y += A v when `accumulate`. Each entry is summed over the columns in order,
/// starting from zero, the order (and so the rounding) of Eigen's matrix-vector kernel; for the
/// few rows and columns of a gain matrix this loop is several times faster than that kernel.
/// Its callers are compiled without auto-vectorization (framework/CMakeLists.txt).
inline void multiply(const RowMatrix& A, const double* v, double* y, bool accumulate = false) {
  const Eigen::Index rows = A.rows();
  const Eigen::Index cols = A.cols();
  const double* a = A.data();
  for (Eigen::Index i = 0; i < rows; ++i, a += cols) {
    double c = 0.0;
    for (Eigen::Index j = 0; j < cols; ++j) c += a[j] * v[j];
    y[i] = accumulate ? y[i] + c : c;
  }
}

}  // namespace smc::detail
