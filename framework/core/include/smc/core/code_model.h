#pragma once
/// @file code_model.h
/// What a controller, a reaching law or an estimator hands a code generator (`smc codegen`):
/// its kind, the constants that re-create its arithmetic sample by sample, and the parts it
/// composes. A component that cannot be generated says so, and why, instead of being left out.

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace smc {

/// A component as a generator sees it.
struct CodeModel {
  std::string kind;     ///< The generator's name for it ("sliding_mode", "unit_vector", ...).
  std::string refusal;  ///< Non-empty: it cannot be generated; a sentence saying why.
  /// Named constants in the order they are used; a vector is a column, a number is 1×1.
  std::vector<std::pair<std::string, Eigen::MatrixXd>> tables;
  std::vector<CodeModel> parts;  ///< What it composes: a controller's law, a wrapper's inner.

  /// A model that refuses generation: `kind` and why.
  static CodeModel refused(std::string kind, std::string why);

  /// Adds a named constant (a matrix, a vector as a column, or a number).
  CodeModel& add(std::string name, Eigen::MatrixXd value);
  CodeModel& add(std::string name, double value);

  /// True when a table of that name is here.
  bool has(const std::string& name) const;
  /// The table named `name`. @throws InvalidArgument when there is none.
  const Eigen::MatrixXd& table(const std::string& name) const;
  /// The 1×1 table named `name`. @throws InvalidArgument when there is none or it is not 1×1.
  double scalar(const std::string& name) const;

  /// The first refusal in this model or its parts, prefixed by the kinds that lead to it;
  /// empty when all of it can be generated.
  std::string first_refusal() const;
};

}  // namespace smc
