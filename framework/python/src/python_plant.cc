#include "python_plant.h"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <smc/base/error.h>
#include <smc/process_plants.h>

#include "bindings.h"
#include "convert.h"

namespace smc::python {

namespace {

// A study's worker thread (made by C++, unknown to Python) keeps the Python thread state it
// was given on its first call until it ends: creating one per call costs ~25 us.
struct KeptThreadState {
  bool kept = false;
  ~KeptThreadState() {
    if (kept && Py_IsInitialized() != 0) {
      py::gil_scoped_acquire gil;
      gil.dec_ref();  // The state goes with this scope.
    }
  }
};

// "TypeError: text" of a Python exception, without pybind11's traceback lines.
std::string describe(py::error_already_set& e) {
  std::string text;
  try {
    text = py::str(e.value());
  } catch (const py::error_already_set&) {
    text = "(its message could not be read)";
  }
  return std::string(py::str(e.type().attr("__name__"))) + (text.empty() ? "" : ": " + text);
}

// Runs `call` with the GIL held; a Python exception becomes an smc::Error with its text, so
// that no Python object travels through the C++ that called the plant. Ctrl-C inside the
// plant ends the call, and is raised again once Python runs (PyErr_SetInterrupt).
template <typename Call>
auto with_python(const std::string& what, Call&& call) -> decltype(call()) {
  thread_local KeptThreadState kept;
  const bool foreign = !kept.kept && PyGILState_GetThisThreadState() == nullptr;
  py::gil_scoped_acquire gil;
  if (foreign) {
    gil.inc_ref();
    kept.kept = true;
  }
  std::string message;
  try {
    return call();
  } catch (py::error_already_set& e) {
    message = describe(e);  // First: re-arming Ctrl-C makes the next Python call raise.
    if (e.matches(PyExc_KeyboardInterrupt)) PyErr_SetInterrupt();
  } catch (const py::cast_error& e) {
    message = std::string("returned a value of the wrong type (") + e.what() + ")";
  }
  throw Error(what + ": " + message);
}

Eigen::VectorXd vector_of(py::handle value, Eigen::Index size, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 1 || a.size() != size) {
    throw InvalidArgument(what + " must be " + std::to_string(size) +
                          " numbers (a 1-D array), not " + std::string(py::repr(value)));
  }
  return Eigen::Map<const Eigen::VectorXd>(a.data(), size);
}

}  // namespace

PythonPlant::PythonPlant(py::object instance, py::object helpers)
    : instance_(std::move(instance)), helpers_(std::move(helpers)) {
  derivatives_ = instance_.attr("derivatives");
  name_ = py::str(py::type::handle_of(instance_).attr("__name__"));
}

PythonPlant::~PythonPlant() {
  if (Py_IsInitialized() == 0) {  // Finalized: the objects are gone with the interpreter.
    (void)instance_.release();
    (void)helpers_.release();
    (void)derivatives_.release();
    return;
  }
  py::gil_scoped_acquire gil;
  derivatives_ = py::object();
  helpers_ = py::object();
  instance_ = py::object();
}

PlantInfo PythonPlant::do_info() const {
  return with_python(name_ + ".info()", [&] {
    const py::dict d = helpers_.attr("_info")(instance_);
    PlantInfo info;
    info.name = d["name"].cast<std::string>();
    info.version = d["version"].cast<std::string>();
    info.description = d["description"].cast<std::string>();
    info.state_names = d["states"].cast<std::vector<std::string>>();
    info.state_units = d["state_units"].cast<std::vector<std::string>>();
    info.input_names = d["inputs"].cast<std::vector<std::string>>();
    info.input_units = d["input_units"].cast<std::vector<std::string>>();
    info.input_min = d["input_min"].cast<std::vector<double>>();
    info.input_max = d["input_max"].cast<std::vector<double>>();
    info.linear_model_is_jacobian = d["linear_model_is_jacobian"].cast<bool>();
    return info;
  });
}

std::vector<ParameterSpec> PythonPlant::do_parameters() const {
  return with_python(name_ + ".parameters()", [&] {
    std::vector<ParameterSpec> specs;
    for (py::handle item : helpers_.attr("_parameters")(instance_)) {
      const py::tuple t = py::reinterpret_borrow<py::tuple>(item);
      ParameterSpec spec;
      spec.name = t[0].cast<std::string>();
      const std::string where = name_ + " parameter '" + spec.name + "'";
      spec.kind = kind_from_name(t[1].cast<std::string>(), where);
      spec.description = t[2].cast<std::string>();
      spec.unit = t[3].cast<std::string>();
      if (!t[4].is_none()) {
        spec.default_value = to_parameter_value(t[4], where, name_, spec.kind);
      }
      specs.push_back(std::move(spec));
    }
    return specs;
  });
}

void PythonPlant::do_configure(const ParameterSet& resolved) {
  with_python(name_ + ".configure()", [&] {
    py::dict params;
    for (const auto& [name, value] : resolved.values()) params[py::str(name)] = to_python(value);
    helpers_.attr("_configure")(instance_, params);
  });
}

LinearModel PythonPlant::do_linear_model() const {
  std::optional<LinearModel> given = with_python(name_ + ".linear_model()", [&] {
    const py::object r = helpers_.attr("_linear_model")(instance_);
    if (r.is_none()) return std::optional<LinearModel>();
    const py::tuple t = r;
    LinearModel model;
    model.A = t[0].cast<Eigen::MatrixXd>();
    model.B = t[1].cast<Eigen::MatrixXd>();
    return std::optional<LinearModel>(std::move(model));
  });
  if (given) return *given;
  return Plant::do_linear_model();  // Central differences of derivatives().
}

OperatingPoint PythonPlant::do_operating_point() const {
  std::optional<OperatingPoint> given = with_python(name_ + ".operating_point()", [&] {
    const py::object r = helpers_.attr("_operating_point")(instance_);
    if (r.is_none()) return std::optional<OperatingPoint>();
    const py::tuple t = r;
    return std::optional<OperatingPoint>(
        OperatingPoint{t[0].cast<Eigen::VectorXd>(), t[1].cast<Eigen::VectorXd>()});
  });
  if (given) return *given;
  return Plant::do_operating_point();
}

void PythonPlant::do_actual_inputs(const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& u,
                                   Eigen::Ref<Eigen::VectorXd> actual) const {
  const bool given = with_python(name_ + ".actual_inputs()", [&] {
    const py::object r =
        helpers_.attr("_actual_inputs")(instance_, py::array_t<double>(x.size(), x.data()),
                                        py::array_t<double>(u.size(), u.data()));
    if (r.is_none()) return false;
    actual = vector_of(r, actual.size(), name_ + ".actual_inputs()");
    return true;
  });
  if (!given) Plant::do_actual_inputs(x, u, actual);
}

void PythonPlant::do_derivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& u,
                                 Eigen::Ref<Eigen::VectorXd> dx) const {
  with_python(name_ + ".derivatives()", [&] {
    const py::object r = derivatives_(t, py::array_t<double>(x.size(), x.data()),
                                      py::array_t<double>(u.size(), u.data()));
    dx = vector_of(r, dx.size(), name_ + ".derivatives()");
  });
}

void bind_python_plants(py::module_& m) {
  m.def(
      "_register_python_plant",
      [](const std::string& reference, py::object cls) {
        // The class stays alive for the process (the registry may outlive the interpreter's
        // objects at exit): one reference, never released.
        PyObject* type = cls.release().ptr();
        register_process_plant(reference, [type]() -> std::shared_ptr<Plant> {
          return with_python("creating the Python plant", [&] {
            py::object instance = py::reinterpret_borrow<py::object>(type)();
            return std::static_pointer_cast<Plant>(std::make_shared<PythonPlant>(
                std::move(instance), py::module_::import("smc._plant")));
          });
        });
      },
      py::arg("reference"), py::arg("cls"));
  m.def("_unregister_python_plant", &unregister_process_plant, py::arg("reference"));
}

}  // namespace smc::python
