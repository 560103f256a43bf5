#pragma once
// Values between Python and C++: JSON documents to Python objects, Python values to JSON
// (configurations, overrides) and to plant parameters, plant parameters to Python.

#include <pybind11/pybind11.h>

#include <smc/core/parameters.h>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace smc::python {

namespace py = pybind11;

/// A JSON value as Python: dicts, lists, floats, ints, str, bool and None.
py::object to_python(const nlohmann::json& value);

/// A plant parameter as Python: float, a 1-D or 2-D NumPy array, a list of str, or a complex
/// array.
py::object to_python(const ParameterValue& value);

/// A Python value as a JSON document of configuration values; `where` names it in errors
/// (a dotted key, "" for the whole configuration). Values: bool, int, float, str, lists and
/// dicts (str keys) of them (the package turns NumPy values into these first).
/// @throws ConfigError naming the dotted key of a value a configuration cannot hold (None, an
///         object, an integer beyond 64 bits, a key that is not a string).
nlohmann::json to_json(py::handle value, const std::string& where);

/// What `value` is, as messages say what was given: 'the string "abc"', "the number 2.5",
/// "the boolean True", "a list of 3 entries", "a dict".
std::string describe_python(py::handle value);

/// A Python value as a plant or component parameter, read as the configuration reads one: a
/// number (not a bool), a string (a list of one name), a list of numbers (a vector), a list
/// of rows (a matrix), a list of strings; with `kind` kComplexVector, real numbers and
/// [re, im] pairs. `where` (the dotted key) and `source` name it in errors.
/// @throws ConfigError naming `where`, saying what was given.
ParameterValue to_parameter_value(py::handle value, const std::string& where,
                                  const std::string& source,
                                  std::optional<ParameterKind> kind = std::nullopt);

/// A parameter kind as Python names it: to_string(kind) with '_' for spaces ("scalar",
/// "vector", "matrix", "string_list", "complex_vector").
std::string kind_name(ParameterKind kind);

/// The kind named `name` (kind_name()). @throws InvalidArgument listing them, naming `where`.
ParameterKind kind_from_name(const std::string& name, const std::string& where);

/// Python keyword arguments (name → value) as plant parameters, read as [plant.params] is.
/// @throws ConfigError naming the parameter whose value is not a parameter.
ParameterSet to_parameters(py::handle kwargs, const std::string& source);

}  // namespace smc::python
