#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <smc/core/parameters.h>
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
    case ParameterKind::kComplexVector:
      return "complex vector";
  }
  return "?";
}

ParameterKind kind_of(const ParameterValue& value) {
  return static_cast<ParameterKind>(value.index());
}

std::string describe(const ParameterValue& value) {
  if (const double* d = std::get_if<double>(&value)) return "the number " + format_number(*d);
  if (const auto* v = std::get_if<Eigen::VectorXd>(&value)) {
    return v->size() == 0 ? "an empty list" : "a list of " + plural(v->size(), "number");
  }
  if (const auto* m = std::get_if<Eigen::MatrixXd>(&value)) {
    return "a " + std::to_string(m->rows()) + "x" + std::to_string(m->cols()) + " matrix";
  }
  if (const auto* c = std::get_if<Eigen::VectorXcd>(&value)) {
    return "a list of " + plural(c->size(), "complex number");
  }
  const auto& words = std::get<std::vector<std::string>>(value);
  if (words.size() == 1) return "the string \"" + words.front() + "\"";
  return words.empty() ? "an empty list" : "a list of " + plural(words.size(), "string");
}

bool accepts(const ParameterSpec& spec, ParameterKind kind) {
  return kind == spec.kind ||
         std::find(spec.also_accepts.begin(), spec.also_accepts.end(), kind) !=
             spec.also_accepts.end() ||
         (spec.kind == ParameterKind::kMatrix &&
          (kind == ParameterKind::kVector || kind == ParameterKind::kScalar)) ||
         (spec.kind == ParameterKind::kComplexVector && kind == ParameterKind::kVector);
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
  if (const auto* c = std::get_if<Eigen::VectorXcd>(&value)) return c->allFinite();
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
const Eigen::VectorXcd& ParameterSet::complex_vector(const std::string& name) const {
  return get_as<Eigen::VectorXcd>(*this, name, ParameterKind::kComplexVector);
}

ParameterSet resolve_parameters(const std::vector<ParameterSpec>& specs, const ParameterSet& given,
                                const std::string& owner) {
  std::vector<std::string> names;
  for (const auto& spec : specs) names.push_back(spec.name);

  for (const auto& [name, value] : given.values()) {
    auto it = std::find_if(specs.begin(), specs.end(),
                           [&name = name](const ParameterSpec& s) { return s.name == name; });
    if (it == specs.end()) {
      throw UnknownParameterError(
          owner, name,
          "'" + owner + "' has no parameter '" + name + "'" + did_you_mean(name, names) +
              "; its parameters are: " + (names.empty() ? std::string("(none)") : join(names)));
    }
    if (!accepts(*it, kind_of(value))) {
      std::string kinds = to_string(it->kind);
      for (ParameterKind k : it->also_accepts) kinds += std::string(" or a ") + to_string(k);
      throw ParameterKindError(owner, name,
                               "parameter '" + name + "' of '" + owner + "' must be a " + kinds,
                               describe(value));
    }
    if (!all_finite(value)) {
      throw ParameterError(owner, name,
                           "parameter '" + name + "' of '" + owner +
                               "' has a NaN or infinite entry; give finite numbers");
    }
  }

  ParameterSet resolved;
  for (const auto& spec : specs) {
    if (given.has(spec.name)) {
      ParameterValue value = given.at(spec.name);
      const ParameterKind kind = kind_of(value);
      const bool kept = std::find(spec.also_accepts.begin(), spec.also_accepts.end(), kind) !=
                        spec.also_accepts.end();
      if (spec.kind == ParameterKind::kMatrix && !kept) {
        if (auto* v = std::get_if<Eigen::VectorXd>(&value)) {
          value = Eigen::MatrixXd(*v);
        } else if (auto* d = std::get_if<double>(&value)) {
          value = Eigen::MatrixXd(Eigen::MatrixXd::Constant(1, 1, *d));
        }
      } else if (spec.kind == ParameterKind::kComplexVector) {
        if (auto* v = std::get_if<Eigen::VectorXd>(&value)) {
          value = Eigen::VectorXcd(v->cast<std::complex<double>>());
        }
      }
      resolved.set(spec.name, std::move(value));
    } else if (spec.default_value) {
      resolved.set(spec.name, *spec.default_value);
    } else if (!spec.optional) {
      throw ParameterError(owner, spec.name,
                           "'" + owner + "' needs parameter '" + spec.name + "' (" +
                               to_string(spec.kind) + (spec.description.empty() ? "" : ": ") +
                               spec.description + ")");
    }
  }
  return resolved;
}

namespace {

std::string matrix_refusal(const Eigen::MatrixXd& value, double limit) {
  if (value.size() == 0) return {};
  if (!value.allFinite()) return "has a non-finite entry (nan or inf); give a number";
  const double largest = value.cwiseAbs().maxCoeff();
  if (largest <= limit) return {};
  return "has an entry of magnitude " + format_number(largest) + ", above the " +
         format_number(limit) + " that a design can use without overflow; give a smaller value";
}

}  // namespace

std::string magnitude_refusal(const ParameterValue& value, double limit) {
  if (const double* d = std::get_if<double>(&value)) {
    return matrix_refusal(Eigen::MatrixXd::Constant(1, 1, *d), limit);
  }
  if (const auto* v = std::get_if<Eigen::VectorXd>(&value)) return matrix_refusal(*v, limit);
  if (const auto* m = std::get_if<Eigen::MatrixXd>(&value)) return matrix_refusal(*m, limit);
  if (const auto* c = std::get_if<Eigen::VectorXcd>(&value)) {
    const std::string re = matrix_refusal(c->real(), limit);
    return re.empty() ? matrix_refusal(c->imag(), limit) : re;
  }
  return {};
}

}  // namespace smc
