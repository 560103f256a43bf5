#include "convert.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <algorithm>
#include <limits>

#include <smc/compose/config.h>

namespace smc::python {

py::object to_python(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(value.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(value.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& item : value) list.append(to_python(item));
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [key, item] : value.items()) dict[py::str(key)] = to_python(item);
      return dict;
    }
    default:
      return py::none();  // Binary and discarded values do not occur in smc's documents.
  }
}

py::object to_python(const ParameterValue& value) {
  return std::visit(
      [](const auto& v) -> py::object {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          return py::float_(v);
        } else {
          return py::cast(v);
        }
      },
      value);
}

namespace {

[[noreturn]] void not_toml(py::handle value, const std::string& where) {
  const std::string type = py::str(py::type::handle_of(value).attr("__name__"));
  const std::string hint = value.is_none() ? "; leave the key out instead of giving None"
                                           : "; give a number, a string, a bool, a list or a dict";
  throw ConfigError(where + ": a Python " + type + " is not a configuration value" + hint);
}

void push(toml::array& array, py::handle value, const std::string& where);

void insert(toml::table& table, const std::string& key, py::handle value,
            const std::string& where) {
  toml::array one;
  push(one, value, where);
  table.insert_or_assign(key, std::move(*one.begin()));
}

void push(toml::array& array, py::handle value, const std::string& where) {
  if (py::isinstance<py::bool_>(value)) {
    array.push_back(value.cast<bool>());
  } else if (py::isinstance<py::int_>(value)) {
    try {
      array.push_back(value.cast<std::int64_t>());
    } catch (const py::cast_error&) {
      throw ConfigError(where + ": the integer " + std::string(py::str(value)) +
                        " does not fit in 64 bits");
    }
  } else if (py::isinstance<py::float_>(value)) {
    array.push_back(value.cast<double>());
  } else if (py::isinstance<py::str>(value)) {
    array.push_back(value.cast<std::string>());
  } else if (py::isinstance<py::dict>(value)) {
    array.push_back(to_toml_table(value, where));
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    toml::array inner;
    std::size_t i = 0;
    for (py::handle item : value) {
      push(inner, item, where + "[" + std::to_string(i++) + "]");
    }
    array.push_back(std::move(inner));
  } else {
    not_toml(value, where);
  }
}

}  // namespace

toml::table to_toml_table(py::handle dict, const std::string& where) {
  if (!py::isinstance<py::dict>(dict)) not_toml(dict, where);
  toml::table table;
  for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(dict)) {
    if (!py::isinstance<py::str>(key)) {
      throw ConfigError(where + ": the key " + std::string(py::repr(key)) +
                        " is not a string; configuration keys are strings");
    }
    const std::string name = key.cast<std::string>();
    insert(table, name, value, where.empty() ? name : where + "." + name);
  }
  return table;
}

toml::array to_toml_value(py::handle value, const std::string& where) {
  toml::array one;
  push(one, value, where);
  return one;
}

namespace {

constexpr ParameterKind kKinds[] = {ParameterKind::kScalar, ParameterKind::kVector,
                                    ParameterKind::kMatrix, ParameterKind::kStrings,
                                    ParameterKind::kComplexVector};

}  // namespace

std::string kind_name(ParameterKind kind) {
  std::string name = to_string(kind);
  std::replace(name.begin(), name.end(), ' ', '_');
  return name;
}

ParameterKind kind_from_name(const std::string& name, const std::string& where) {
  std::vector<std::string> names;
  for (const ParameterKind kind : kKinds) {
    if (kind_name(kind) == name) return kind;
    names.push_back(kind_name(kind));
  }
  throw InvalidArgument(where + ": unknown parameter kind '" + name + "'; use " + join(names));
}

ParameterSet to_parameters(py::handle kwargs, const std::string& source) {
  ParameterSet set;
  if (kwargs.is_none()) return set;
  for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(kwargs)) {
    const std::string name = key.cast<std::string>();
    const toml::array one = to_toml_value(value, name);
    set.set(name, compose::to_parameter(*one.begin(), name, source));
  }
  return set;
}

}  // namespace smc::python
