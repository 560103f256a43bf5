#pragma once
// smc's exceptions as Python's: smc.Error and below it ConfigError (UnknownKeyError),
// PluginError (with .kind), DesignError (with .stage; CareError) and InvalidArgument (also a
// ValueError; .component and .parameter for a refused parameter).

#include <pybind11/pybind11.h>

namespace smc::python {

/// Creates the exception classes in `module` and translates smc's C++ exceptions to them.
void bind_errors(pybind11::module_& module);

}  // namespace smc::python
