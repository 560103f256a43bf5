#pragma once
/// @file parameters.h
/// Named plant parameters: scalars, vectors, matrices and string lists, with specifications.

#include <smc/base/export.h>
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace smc {

/// What a parameter holds. A TOML number is a scalar, an array of numbers a vector, an array
/// of arrays of numbers a matrix (rows), an array of strings (or one string) a string list. A
/// complex vector is read only where a spec asks for one: numbers and [re, im] pairs.
enum class ParameterKind { kScalar, kVector, kMatrix, kStrings, kComplexVector };

/// Human name of a kind ("scalar", "vector", "matrix", "string list", "complex vector").
SMC_API const char* to_string(ParameterKind kind);

using ParameterValue = std::variant<double, Eigen::VectorXd, Eigen::MatrixXd,
                                    std::vector<std::string>, Eigen::VectorXcd>;

/// Kind of a value.
SMC_API ParameterKind kind_of(const ParameterValue& value);

/// A value as messages show what was given: "the number 5", "a list of 3 numbers", "a 2x3
/// matrix", "the string \"abc\"", "a list of 2 strings", "a list of 2 complex numbers".
SMC_API std::string describe(const ParameterValue& value);

/// One parameter a plant or component accepts. A parameter without a default is required
/// unless it is `optional`.
struct ParameterSpec {
  std::string name;
  ParameterKind kind = ParameterKind::kScalar;
  std::string description;
  std::string unit;
  std::optional<ParameterValue> default_value;
  /// Other kinds accepted as given, e.g. a scalar for a per-channel vector (the same value in
  /// every channel); the owner interprets them.
  std::vector<ParameterKind> also_accepts = {};
  /// May be left out although it has no default (the owner decides what its absence means).
  bool optional = false;
};

/// Whether `spec` takes a value of `kind`: its own kind, one of `also_accepts`, or one that
/// resolve_parameters() converts (a vector or scalar for a matrix, a vector for a complex
/// vector).
SMC_API bool accepts(const ParameterSpec& spec, ParameterKind kind);

/// A set of named parameter values. Accessors throw InvalidArgument on a missing name or a
/// kind mismatch, naming both.
class SMC_API ParameterSet {
 public:
  ParameterSet() = default;

  void set(const std::string& name, ParameterValue value) { values_[name] = std::move(value); }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const std::map<std::string, ParameterValue>& values() const { return values_; }

  const ParameterValue& at(const std::string& name) const;
  double scalar(const std::string& name) const;
  const Eigen::VectorXd& vector(const std::string& name) const;
  const Eigen::MatrixXd& matrix(const std::string& name) const;
  const std::vector<std::string>& strings(const std::string& name) const;
  const Eigen::VectorXcd& complex_vector(const std::string& name) const;

 private:
  std::map<std::string, ParameterValue> values_;
};

/// Merges `given` over the defaults of `specs`. A vector or scalar given for a matrix becomes
/// a one-column or 1×1 matrix; kinds in `also_accepts` are kept as given.
/// @throws ParameterError (an InvalidArgument) with `owner` as its component, for an unknown
///         name (UnknownParameterError, with the nearest known one), a kind mismatch
///         (ParameterKindError, saying what was given), a non-finite number, or a required
///         parameter left out.
SMC_API ParameterSet resolve_parameters(const std::vector<ParameterSpec>& specs,
                                        const ParameterSet& given, const std::string& owner);

/// The largest magnitude of a controller gain, width or uncertainty bound: a design forms
/// products of them, which must stay finite.
inline constexpr double kMaxGain = 1e15;

/// Why `value` cannot be given to a design: "has a non-finite entry ..." or "has an entry of
/// magnitude M, above the `limit` ..." with the fix; empty when it can (and for strings).
SMC_API std::string magnitude_refusal(const ParameterValue& value, double limit = kMaxGain);

}  // namespace smc
