#include <smc/error.h>
#include <smc/nearest.h>
#include <smc/parameters.h>
#include <algorithm>
#include <cmath>

namespace smc {

const char* to_string(ParameterKind kind) {
  switch (kind) {
    case ParameterKind::kScalar:
      return "scalar";
    case ParameterKind::kVector:
      return "vector";
    case ParameterKind::kMatrix:
      return "matrix";
    case ParameterKind::kStrings:
      return "string list";
  }
  return "?";
}

ParameterKind kind_of(const ParameterValue& value) {
  return static_cast<ParameterKind>(value.index());
}

namespace {

template <typename T>
const T& get_as(const ParameterSet& set, const std::string& name, ParameterKind kind) {
  const ParameterValue& value = set.at(name);
  if (const T* p = std::get_if<T>(&value)) return *p;
  throw InvalidArgument("parameter '" + name + "' is a " + to_string(kind_of(value)) + ", but a " +
                        to_string(kind) + " was asked for");
}

bool all_finite(const ParameterValue& value) {
  if (const double* d = std::get_if<double>(&value)) return std::isfinite(*d);
  if (const auto* v = std::get_if<Eigen::VectorXd>(&value)) return v->allFinite();
  if (const auto* m = std::get_if<Eigen::MatrixXd>(&value)) return m->allFinite();
  return true;
}

}  // namespace

const ParameterValue& ParameterSet::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) {
    std::vector<std::string> names;
    for (const auto& [key, _] : values_) names.push_back(key);
    throw InvalidArgument("no parameter '" + name + "'" + did_you_mean(name, names) +
                          "; known: " + join(names));
  }
  return it->second;
}

double ParameterSet::scalar(const std::string& name) const {
  return get_as<double>(*this, name, ParameterKind::kScalar);
}
const Eigen::VectorXd& ParameterSet::vector(const std::string& name) const {
  return get_as<Eigen::VectorXd>(*this, name, ParameterKind::kVector);
}
const Eigen::MatrixXd& ParameterSet::matrix(const std::string& name) const {
  return get_as<Eigen::MatrixXd>(*this, name, ParameterKind::kMatrix);
}
const std::vector<std::string>& ParameterSet::strings(const std::string& name) const {
  return get_as<std::vector<std::string>>(*this, name, ParameterKind::kStrings);
}

ParameterSet resolve_parameters(const std::vector<ParameterSpec>& specs, const ParameterSet& given,
                                const std::string& plant_name) {
  std::vector<std::string> names;
  for (const auto& spec : specs) names.push_back(spec.name);

  for (const auto& [name, value] : given.values()) {
    auto it = std::find_if(specs.begin(), specs.end(),
                           [&](const ParameterSpec& s) { return s.name == name; });
    if (it == specs.end()) {
      throw InvalidArgument(
          "plant '" + plant_name + "' has no parameter '" + name + "'" + did_you_mean(name, names) +
          "; its parameters are: " + (names.empty() ? std::string("(none)") : join(names)));
    }
    ParameterKind kind = kind_of(value);
    // A single row given for a vector parameter, or a vector for a one-column matrix, is fine.
    const bool ok = kind == it->kind ||
                    (it->kind == ParameterKind::kMatrix && kind == ParameterKind::kVector) ||
                    (it->kind == ParameterKind::kMatrix && kind == ParameterKind::kScalar);
    if (!ok) {
      throw InvalidArgument("parameter '" + name + "' of plant '" + plant_name + "' must be a " +
                            to_string(it->kind) + ", got a " + to_string(kind));
    }
    if (!all_finite(value)) {
      throw InvalidArgument("parameter '" + name + "' of plant '" + plant_name +
                            "' has a NaN or infinite entry; give finite numbers");
    }
  }

  ParameterSet resolved;
  for (const auto& spec : specs) {
    if (given.has(spec.name)) {
      ParameterValue value = given.at(spec.name);
      if (spec.kind == ParameterKind::kMatrix) {
        if (auto* v = std::get_if<Eigen::VectorXd>(&value)) {
          value = Eigen::MatrixXd(*v);
        } else if (auto* d = std::get_if<double>(&value)) {
          value = Eigen::MatrixXd(Eigen::MatrixXd::Constant(1, 1, *d));
        }
      }
      resolved.set(spec.name, std::move(value));
    } else if (spec.default_value) {
      resolved.set(spec.name, *spec.default_value);
    } else {
      throw InvalidArgument("plant '" + plant_name + "' needs parameter '" + spec.name + "' (" +
                            to_string(spec.kind) + (spec.description.empty() ? "" : ": ") +
                            spec.description + "); set it under [plant.params]");
    }
  }
  return resolved;
}

}  // namespace smc
