// What a component hands a code generator.

#include <smc/base/error.h>
#include <smc/core/code_model.h>

namespace smc {

CodeModel CodeModel::refused(std::string kind, std::string why) {
  CodeModel model;
  model.kind = std::move(kind);
  model.refusal = std::move(why);
  return model;
}

CodeModel& CodeModel::add(std::string name, Eigen::MatrixXd value) {
  tables.emplace_back(std::move(name), std::move(value));
  return *this;
}

CodeModel& CodeModel::add(std::string name, double value) {
  return add(std::move(name), Eigen::MatrixXd::Constant(1, 1, value));
}

bool CodeModel::has(const std::string& name) const {
  for (const auto& [key, value] : tables) {
    if (key == name) return true;
  }
  return false;
}

const Eigen::MatrixXd& CodeModel::table(const std::string& name) const {
  for (const auto& [key, value] : tables) {
    if (key == name) return value;
  }
  throw InvalidArgument("code model '" + kind + "' has no table '" + name + "'");
}

double CodeModel::scalar(const std::string& name) const {
  const Eigen::MatrixXd& value = table(name);
  if (value.size() != 1) {
    throw InvalidArgument("code model '" + kind + "': table '" + name + "' is not a number");
  }
  return value(0, 0);
}

std::string CodeModel::first_refusal() const {
  if (!refusal.empty()) return refusal;
  for (const CodeModel& part : parts) {
    const std::string why = part.first_refusal();
    if (!why.empty()) return why;
  }
  return {};
}

}  // namespace smc
