#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <smc/core/linear_model.h>
#include <set>

namespace smc {

void validate(const LinearModel& model) {
  const auto n = model.A.rows();
  if (n == 0) throw InvalidArgument("the linear model has no states: A is empty");
  if (model.A.cols() != n) {
    throw InvalidArgument("A must be square, got " + std::to_string(n) + "x" +
                          std::to_string(model.A.cols()));
  }
  if (model.B.rows() != n || model.B.cols() == 0) {
    throw InvalidArgument("B must be " + std::to_string(n) + "xm with m >= 1 (A is " +
                          std::to_string(n) + "x" + std::to_string(n) + "), got " +
                          std::to_string(model.B.rows()) + "x" + std::to_string(model.B.cols()));
  }
  if (!model.A.allFinite()) throw InvalidArgument("A has a NaN or infinite entry");
  if (!model.B.allFinite()) throw InvalidArgument("B has a NaN or infinite entry");
  if (static_cast<Eigen::Index>(model.state_names.size()) != n) {
    throw InvalidArgument("the model has " + std::to_string(n) + " states but " +
                          std::to_string(model.state_names.size()) + " state names");
  }
  if (static_cast<Eigen::Index>(model.input_names.size()) != model.B.cols()) {
    throw InvalidArgument("the model has " + std::to_string(model.B.cols()) + " inputs but " +
                          std::to_string(model.input_names.size()) + " input names");
  }
}

Eigen::Index state_index(const LinearModel& model, const std::string& name) {
  return static_cast<Eigen::Index>(index_of("state", name, model.state_names));
}

}  // namespace smc
