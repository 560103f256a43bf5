// The compiled half of the `smc` package (smc/_smc*.so); smc/__init__.py is the other.

#include <pybind11/pybind11.h>
#include <pybind11/stl/filesystem.h>

#include <smc/core/integrator.h>
#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <smc/designers/designers.h>

#include "bindings.h"
#include "config_input.h"
#include "errors.h"

PYBIND11_MODULE(_smc, module) {
  namespace py = pybind11;
  module.doc() = "smc's C++ core: design, simulation and studies of sliding-mode controllers";
  smc::python::bind_errors(module);
  py::module_ linalg = module.def_submodule("linalg", "Linear algebra of control design");
  smc::python::bind_linalg(linalg);
  smc::python::bind_plants(module);
  smc::python::bind_python_plants(module);
  smc::python::bind_studies(module);
  smc::python::bind_sweeps(module);
  // The components a configuration that names none uses: the registries' own defaults.
  py::dict defaults;
  defaults["designer"] = smc::kDefaultDesigner;
  defaults["law"] = smc::kDefaultReachingLaw;
  defaults["smoothing"] = smc::kDefaultSmoothing;
  defaults["integrator"] = smc::kDefaultIntegrator;
  module.attr("DEFAULTS") = defaults;
  py::module_ study = module.def_submodule("study", "The study API: problems designed and flown");
  smc::python::bind_study_api(study);
  module.def("_set_plugin_folder", &smc::python::set_plugin_folder, py::arg("folder"),
             "The folder of the shipped plugins (set by the package at import).");
}
