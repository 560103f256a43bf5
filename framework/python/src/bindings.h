#pragma once
// The parts of the _smc module, each bound by its own file.

#include <pybind11/pybind11.h>

#include <smc/core/plant.h>
#include <smc/plugin_loader.h>

namespace smc::python {

/// A loaded plant as Python holds it (smc.Plant._handle).
struct PlantHandle {
  LoadedPlant loaded;
};

/// check_plant() of `plant` (the checks of `smc plugins --check`) as a dict: passed, items
/// (level, check, detail) and the report's text. Releases the GIL while it checks.
pybind11::dict check_report(const Plant& plant);

void bind_linalg(pybind11::module_& linalg);
void bind_plants(pybind11::module_& module);
void bind_python_plants(pybind11::module_& module);
void bind_studies(pybind11::module_& module);
/// smc.study: the study API (Choice, Problem, PreparedProblem, evaluate, with_overrides).
void bind_study_api(pybind11::module_& study);
void bind_sweeps(pybind11::module_& module);

}  // namespace smc::python
