#include "convert.h"

#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <algorithm>
#include <cmath>
#include <limits>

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

[[noreturn]] void not_a_value(py::handle value, const std::string& where) {
  const std::string type = py::str(py::type::handle_of(value).attr("__name__"));
  const std::string hint = value.is_none() ? "; leave the key out instead of giving None"
                                           : "; give a number, a string, a bool, a list or a dict";
  throw ConfigError(where + ": a Python " + type + " is not a configuration value" + hint);
}

bool is_list(py::handle value) {
  return py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value);
}

bool is_number(py::handle value) {
  return !py::isinstance<py::bool_>(value) &&
         (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value));
}

}  // namespace

nlohmann::json to_json(py::handle value, const std::string& where) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) {
    try {
      return value.cast<std::int64_t>();
    } catch (const py::cast_error&) {
      throw ConfigError(where + ": the integer " + std::string(py::str(value)) +
                        " does not fit in 64 bits");
    }
  }
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    nlohmann::json object = nlohmann::json::object();
    for (const auto& [key, item] : py::reinterpret_borrow<py::dict>(value)) {
      if (!py::isinstance<py::str>(key)) {
        throw ConfigError(where + ": the key " + std::string(py::repr(key)) +
                          " is not a string; configuration keys are strings");
      }
      const std::string name = key.cast<std::string>();
      object[name] = to_json(item, where.empty() ? name : where + "." + name);
    }
    return object;
  }
  if (is_list(value)) {
    nlohmann::json array = nlohmann::json::array();
    std::size_t i = 0;
    for (py::handle item : value) {
      array.push_back(to_json(item, where + "[" + std::to_string(i++) + "]"));
    }
    return array;
  }
  not_a_value(value, where);
}

std::string describe_python(py::handle value) {
  if (py::isinstance<py::bool_>(value)) {
    return std::string("the boolean ") + (value.cast<bool>() ? "True" : "False");
  }
  if (is_number(value)) return "the number " + std::string(py::repr(value));
  if (py::isinstance<py::str>(value)) return "the string \"" + value.cast<std::string>() + "\"";
  if (is_list(value)) {
    const std::size_t n = py::len(value);
    return n == 0 ? std::string("an empty list")
                  : "a list of " + std::to_string(n) + (n == 1 ? " entry" : " entries");
  }
  if (py::isinstance<py::dict>(value)) return "a dict";
  if (value.is_none()) return "None";
  return "a Python " + std::string(py::str(py::type::handle_of(value).attr("__name__")));
}

namespace {

[[noreturn]] void bad_parameter(const std::string& where, const std::string& source,
                                const std::string& message) {
  throw ConfigError((source.empty() ? std::string() : source + ": ") + where + ": " + message);
}

double finite_number(py::handle value, const std::string& where, const std::string& source) {
  const double v = value.cast<double>();
  if (!std::isfinite(v)) bad_parameter(where, source, "must be finite");
  return v;
}

// Rows of numbers (or a flat list, as a column), as the configuration's to_matrix() reads them.
Eigen::MatrixXd to_matrix(py::handle list, const std::string& where, const std::string& source) {
  const py::sequence rows = py::reinterpret_borrow<py::sequence>(list);
  const auto n = static_cast<Eigen::Index>(py::len(rows));
  if (n == 0) {
    bad_parameter(
        where, source,
        "must be a non-empty array of numbers or an array of rows, got " + describe_python(list));
  }
  if (!is_list(rows[0])) {
    Eigen::MatrixXd column(n, 1);
    for (Eigen::Index i = 0; i < n; ++i) {
      const py::handle item = rows[static_cast<std::size_t>(i)];
      if (!is_number(item)) {
        bad_parameter(where, source,
                      "entry " + std::to_string(i + 1) + " is " + describe_python(item) +
                          "; entries must be numbers");
      }
      column(i, 0) = finite_number(item, where, source);
    }
    return column;
  }
  const auto cols = static_cast<Eigen::Index>(py::len(rows[0]));
  Eigen::MatrixXd m(n, cols);
  for (Eigen::Index i = 0; i < n; ++i) {
    const py::handle row = rows[static_cast<std::size_t>(i)];
    if (!is_list(row) || static_cast<Eigen::Index>(py::len(row)) != cols || cols == 0) {
      bad_parameter(where, source,
                    "row " + std::to_string(i + 1) + " is " + describe_python(row) +
                        "; every row has " + std::to_string(cols) + " numbers");
    }
    const py::sequence entries = py::reinterpret_borrow<py::sequence>(row);
    for (Eigen::Index j = 0; j < cols; ++j) {
      const py::handle item = entries[static_cast<std::size_t>(j)];
      if (!is_number(item)) {
        bad_parameter(where, source,
                      "row " + std::to_string(i + 1) + ", entry " + std::to_string(j + 1) + " is " +
                          describe_python(item) + "; entries must be numbers");
      }
      m(i, j) = finite_number(item, where, source);
    }
  }
  return m;
}

Eigen::VectorXcd complex_list(py::handle value, const std::string& where,
                              const std::string& source) {
  if (!is_list(value) || py::len(value) == 0) {
    bad_parameter(where, source, "must be a non-empty array of real numbers and [re, im] pairs");
  }
  Eigen::VectorXcd out(static_cast<Eigen::Index>(py::len(value)));
  Eigen::Index i = 0;
  for (py::handle item : value) {
    if (is_number(item)) {
      out(i++) = {item.cast<double>(), 0.0};
      continue;
    }
    if (!is_list(item) || py::len(item) != 2 ||
        !is_number(py::reinterpret_borrow<py::sequence>(item)[0]) ||
        !is_number(py::reinterpret_borrow<py::sequence>(item)[1])) {
      bad_parameter(where, source, "each entry is a number (a real value) or [re, im] (re ± j·im)");
    }
    const py::sequence pair = py::reinterpret_borrow<py::sequence>(item);
    out(i++) = {pair[0].cast<double>(), pair[1].cast<double>()};
  }
  return out;
}

}  // namespace

ParameterValue to_parameter_value(py::handle value, const std::string& where,
                                  const std::string& source, std::optional<ParameterKind> kind) {
  if (kind == ParameterKind::kComplexVector) return complex_list(value, where, source);
  if (is_list(value) && py::len(value) > 0) {
    bool complex = false;
    for (py::handle item : value) complex = complex || PyComplex_Check(item.ptr()) != 0;
    if (complex) {  // Python complex numbers: a complex vector (a pole set).
      Eigen::VectorXcd poles(static_cast<Eigen::Index>(py::len(value)));
      Eigen::Index i = 0;
      for (py::handle item : value) {
        if (!is_number(item) && PyComplex_Check(item.ptr()) == 0) {
          bad_parameter(where, source,
                        "entry " + std::to_string(i + 1) + " is " + describe_python(item) +
                            " among complex numbers");
        }
        poles(i++) = item.cast<std::complex<double>>();
      }
      return poles;
    }
  }
  if (is_number(value)) return finite_number(value, where, source);
  if (py::isinstance<py::str>(value)) return std::vector<std::string>{value.cast<std::string>()};
  if (is_list(value) && py::len(value) > 0) {
    std::size_t strings = 0;
    const std::size_t size = py::len(value);
    for (py::handle item : value) strings += py::isinstance<py::str>(item) ? 1 : 0;
    if (strings == size) return value.cast<std::vector<std::string>>();
    if (strings > 0) {
      const bool odd_string = 2 * strings <= size;
      std::size_t i = 0;
      for (py::handle item : value) {
        ++i;
        if (py::isinstance<py::str>(item) != odd_string) continue;
        bad_parameter(where, source,
                      "entry " + std::to_string(i) + " is " + describe_python(item) + " among " +
                          (odd_string ? "numbers" : "strings") +
                          "; a list holds only numbers (or rows) or only strings");
      }
    }
    const Eigen::MatrixXd m = to_matrix(value, where, source);
    if (!is_list(py::reinterpret_borrow<py::sequence>(value)[0])) return Eigen::VectorXd(m.col(0));
    return m;
  }
  bad_parameter(where, source,
                "a parameter must be a number, an array of numbers, an array of rows, a string or "
                "an array of strings; got " +
                    describe_python(value));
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
    set.set(name, to_parameter_value(value, name, source));
  }
  return set;
}

}  // namespace smc::python
