#pragma once
// A plant written in Python (a subclass of smc.PythonPlant) behind the C++ Plant interface.
// Every call takes the GIL, so such plants run one call at a time: for prototyping.

#include <pybind11/pybind11.h>

#include <smc/core/plant.h>

namespace smc::python {

class PythonPlant final : public Plant {
 public:
  /// `instance` is the user's plant; `helpers` the package's smc._plant module, which turns
  /// what the instance returns into plain values. Call with the GIL held.
  PythonPlant(pybind11::object instance, pybind11::object helpers);
  ~PythonPlant() override;

 protected:
  PlantInfo do_info() const override;
  std::vector<ParameterSpec> do_parameters() const override;
  void do_configure(const ParameterSet& resolved) override;
  LinearModel do_linear_model() const override;
  OperatingPoint do_operating_point() const override;
  void do_actual_inputs(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u,
                        Eigen::Ref<Eigen::VectorXd> actual) const override;
  void do_derivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override;

 private:
  pybind11::object instance_;
  pybind11::object helpers_;
  pybind11::object derivatives_;  // The bound method, looked up once.
  std::string name_;              // For messages.
};

}  // namespace smc::python
