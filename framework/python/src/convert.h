#pragma once
// Values between Python and C++: JSON documents to Python objects, Python values to TOML
// (configurations, overrides, plant parameters), plant parameters to Python.

#include <pybind11/pybind11.h>

#include <smc/core/parameters.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>
#include <string>

namespace smc::python {

namespace py = pybind11;

/// A JSON value as Python: dicts, lists, floats, ints, str, bool and None.
py::object to_python(const nlohmann::json& value);

/// A plant parameter as Python: float, a 1-D or 2-D NumPy array, a list of str, or a complex
/// array.
py::object to_python(const ParameterValue& value);

/// A Python dict (str keys) as a TOML table; `where` names it in errors ("config", "plant").
/// Values: bool, int, float, str, lists and dicts of them (the package turns NumPy values
/// into these first).
/// @throws ConfigError naming the dotted key of a value TOML cannot hold (None, an object).
toml::table to_toml_table(py::handle dict, const std::string& where);

/// One Python value as a TOML array of one element (its node is `front()`).
/// @throws ConfigError naming `where` for a value TOML cannot hold.
toml::array to_toml_value(py::handle value, const std::string& where);

/// A parameter kind as Python names it: to_string(kind) with '_' for spaces ("scalar",
/// "vector", "matrix", "string_list", "complex_vector").
std::string kind_name(ParameterKind kind);

/// The kind named `name` (kind_name()). @throws InvalidArgument listing them, naming `where`.
ParameterKind kind_from_name(const std::string& name, const std::string& where);

/// Python keyword arguments (name → value) as plant parameters, read as [plant.params] is.
/// @throws ConfigError naming the parameter whose value is not a parameter.
ParameterSet to_parameters(py::handle kwargs, const std::string& source);

}  // namespace smc::python
