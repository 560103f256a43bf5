#pragma once
/// @file linear_model.h
/// A continuous-time linear time-invariant model ẋ = A x + B u with named channels.

#include <smc/base/export.h>
#include <Eigen/Core>
#include <string>
#include <vector>

namespace smc {

/// Nominal model ẋ = A x + B u. `A` is n×n, `B` is n×m; names have n and m entries.
struct LinearModel {
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
  std::vector<std::string> state_names;
  std::vector<std::string> input_names;

  Eigen::Index num_states() const { return A.rows(); }
  Eigen::Index num_inputs() const { return B.cols(); }
};

/// Checks sizes (A square, B with A's rows, names matching) and finiteness.
/// @throws InvalidArgument naming the first inconsistency.
SMC_API void validate(const LinearModel& model);

/// Index of `name` in `model.state_names`.
/// @throws InvalidArgument listing the state names when it is absent.
SMC_API Eigen::Index state_index(const LinearModel& model, const std::string& name);

}  // namespace smc
