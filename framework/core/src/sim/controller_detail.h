#pragma once
// Checks and offsets shared by the controllers of controller.cc and
// sliding_mode_controller.cc. Internal to the simulator.

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <Eigen/Core>
#include <string>

namespace smc::detail {

/// @throws InvalidArgument unless M is rows×cols and finite.
inline void check_gain(const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols,
                       const char* name) {
  if (M.rows() != rows || M.cols() != cols) {
    throw InvalidArgument(std::string("controller: ") + name + " must be " + std::to_string(rows) +
                          "x" + std::to_string(cols) + ", got " + std::to_string(M.rows()) + "x" +
                          std::to_string(M.cols()));
  }
  if (!M.allFinite()) {
    throw InvalidArgument(std::string("controller: ") + name + " has non-finite entries");
  }
}

/// @throws InvalidArgument unless the offset v is empty (zero) or of `size` finite entries.
inline void check_offset(const Eigen::VectorXd& v, Eigen::Index size, const char* name) {
  if (v.size() == 0) return;
  if (v.size() != size) {
    throw InvalidArgument(std::string("controller: the offset ") + name + " must have " +
                          plural(size, "entry") + ", got " + std::to_string(v.size()));
  }
  if (!v.allFinite()) {
    throw InvalidArgument(std::string("controller: the offset ") + name +
                          " has non-finite entries");
  }
}

/// `v` when it is nonzero somewhere, else empty: a zero offset then costs nothing.
inline Eigen::VectorXd nonzero_or_empty(const Eigen::VectorXd& v) {
  return v.size() > 0 && (v.array() != 0.0).any() ? v : Eigen::VectorXd();
}

/// out = a − b entry by entry (b of a's size), for the deviations x̃ and r̃.
inline void subtract(const double* a, const Eigen::VectorXd& b, double* out) {
  for (Eigen::Index i = 0; i < b.size(); ++i) out[i] = a[i] - b(i);
}

}  // namespace smc::detail
