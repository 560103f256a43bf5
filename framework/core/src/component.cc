#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <smc/core/component.h>

namespace smc {

ParameterSet parameter_set(std::initializer_list<std::pair<std::string, ParameterValue>> values) {
  ParameterSet set;
  for (const auto& [name, value] : values) set.set(name, value);
  return set;
}

ParameterSet resolve_component_parameters(const ComponentInfo& info, const ParameterSet& given) {
  return resolve_parameters(info.parameters, given, info.name);
}

std::string unknown_component_message(const std::string& what, const std::string& name,
                                      const std::vector<std::string>& names) {
  return "unknown " + what + " '" + name + "'" + did_you_mean(name, names) +
         "; available: " + join(names);
}

Eigen::VectorXd per_channel(const ParameterSet& p, const std::string& component,
                            const std::string& name, Eigen::Index m) {
  const ParameterValue& value = p.at(name);
  if (const double* d = std::get_if<double>(&value)) return Eigen::VectorXd::Constant(m, *d);
  const Eigen::VectorXd* v = std::get_if<Eigen::VectorXd>(&value);
  if (v == nullptr || v->size() != m) {
    throw ParameterError(component, name,
                         "must be a number or " + plural(m, "number") +
                             " (one per sliding variable); got " + describe(value));
  }
  return *v;
}

void check_positive(const Eigen::VectorXd& v, const std::string& component, const std::string& name,
                    bool zero_ok) {
  if (v.size() == 0) throw ParameterError(component, name, "is empty");
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v(i)) || v(i) < 0.0 || (!zero_ok && v(i) == 0.0)) {
      throw ParameterError(component, name,
                           std::string("must be ") + (zero_ok ? ">= 0" : "> 0") +
                               " and finite in every channel, got " + format_number(v(i)) +
                               (v.size() > 1 ? " in channel " + std::to_string(i + 1) : ""));
    }
  }
}

}  // namespace smc
