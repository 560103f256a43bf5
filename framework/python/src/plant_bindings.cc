// smc.load_plant(): a plant plugin (or a registered Python plant) loaded and configured, with
// its metadata, parameters, nominal model, operating point, dynamics and consistency check.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <smc/base/error.h>
#include <smc/plant_check.h>
#include <smc/plugin_loader.h>
#include <smc/process_plants.h>
#include <cmath>

#include "bindings.h"
#include "config_input.h"
#include "convert.h"

namespace smc::python {

namespace {

py::dict info_dict(const PlantInfo& info) {
  py::dict d;
  d["name"] = info.name;
  d["version"] = info.version;
  d["description"] = info.description;
  d["states"] = info.state_names;
  d["state_units"] = info.state_units;
  d["inputs"] = info.input_names;
  d["input_units"] = info.input_units;
  d["input_min"] = info.input_min;
  d["input_max"] = info.input_max;
  d["linear_model_is_jacobian"] = info.linear_model_is_jacobian;
  return d;
}

const char* level_text(PlantCheckItem::Level level) {
  switch (level) {
    case PlantCheckItem::Level::kPass:
      return "pass";
    case PlantCheckItem::Level::kWarning:
      return "warning";
    case PlantCheckItem::Level::kFailure:
      return "failure";
  }
  return "failure";
}

PlantHandle load(const std::string& reference, const ParameterSet& params) {
  if (is_process_reference(reference)) return {load_process_plant(reference, params)};
  return {load_plant_shared(resolve_plugin(reference, search_path()), params)};
}

}  // namespace

py::dict check_report(const Plant& plant) {
  PlantCheckReport report;
  {
    py::gil_scoped_release unlocked;
    report = check_plant(plant);
  }
  py::list items;
  for (const PlantCheckItem& item : report.items) {
    items.append(py::dict(py::arg("level") = level_text(item.level), py::arg("check") = item.check,
                          py::arg("detail") = item.detail));
  }
  return py::dict(py::arg("passed") = report.passed(), py::arg("items") = items,
                  py::arg("text") = format_report(report));
}

void bind_plants(py::module_& m) {
  py::class_<PlantHandle>(m, "_Plant")
      .def_property_readonly("info", [](const PlantHandle& p) { return info_dict(p.loaded.info); })
      .def_property_readonly("path", [](const PlantHandle& p) { return p.loaded.path.string(); })
      .def("parameters",
           [](const PlantHandle& p) {
             py::list out;
             const ParameterSet& values = p.loaded.plant->parameter_values();
             for (const ParameterSpec& spec : p.loaded.plant->parameters()) {
               const py::object fallback =
                   spec.default_value ? to_python(*spec.default_value) : py::none();
               const py::object value =
                   values.has(spec.name) ? to_python(values.at(spec.name)) : py::none();
               out.append(py::make_tuple(spec.name, kind_name(spec.kind), spec.description,
                                         spec.unit, fallback, value));
             }
             return out;
           })
      .def("linear_model",
           [](const PlantHandle& p) {
             const LinearModel model = p.loaded.plant->linear_model();
             return py::make_tuple(model.A, model.B);
           })
      .def("operating_point",
           [](const PlantHandle& p) {
             const OperatingPoint point = p.loaded.plant->operating_point();
             return py::make_tuple(point.x, point.u);
           })
      .def(
          "derivatives",
          [](const PlantHandle& p, double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
            Eigen::VectorXd dx = Eigen::VectorXd::Zero(p.loaded.plant->num_states());
            py::gil_scoped_release unlocked;
            p.loaded.plant->derivatives(t, x, u, dx);
            return dx;
          },
          py::arg("t"), py::arg("x"), py::arg("u"))
      .def(
          "actual_inputs",
          [](const PlantHandle& p, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
            Eigen::VectorXd actual = Eigen::VectorXd::Zero(p.loaded.plant->num_inputs());
            py::gil_scoped_release unlocked;
            p.loaded.plant->actual_inputs(x, u, actual);
            return actual;
          },
          py::arg("x"), py::arg("u"))
      .def("check", [](const PlantHandle& p) { return check_report(*p.loaded.plant); });

  m.def(
      "_load_plant",
      [](const std::string& reference, const py::dict& params) {
        ParameterSet given;
        try {
          given = to_parameters(params, "smc.load_plant");
        } catch (const ConfigError& e) {
          throw InvalidArgument(e.what());  // A plant parameter, not a configuration key.
        }
        py::gil_scoped_release unlocked;
        return load(reference, given);
      },
      py::arg("reference"), py::arg("params"));
}

}  // namespace smc::python
