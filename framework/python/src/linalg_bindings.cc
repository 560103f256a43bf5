// smc.linalg: care, dare, lyap, sylvester, place, regular_form, expm and c2d, NumPy in and out.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include <smc/linalg/c2d.h>
#include <smc/linalg/care.h>
#include <smc/linalg/dare.h>
#include <smc/linalg/expm.h>
#include <smc/linalg/lyap.h>
#include <smc/linalg/place.h>
#include <smc/linalg/regular_form.h>

#include "bindings.h"

namespace smc::python {

namespace py = pybind11;

void bind_linalg(py::module_& m) {
  using namespace smc::linalg;
  const auto unlocked = py::call_guard<py::gil_scoped_release>();

  py::class_<CareSolution>(m, "CareSolution", "Stabilizing solution of the CARE")
      .def_readonly("X", &CareSolution::X, "Stabilizing solution, symmetric")
      .def_readonly("K", &CareSolution::K, "R^-1 B^T X, the LQR gain (u = -K x)")
      .def_readonly("closed_loop_poles", &CareSolution::closed_loop_poles,
                    "eig(A - B K), sorted by real part")
      .def_readonly("residual", &CareSolution::residual, "care_residual() of X")
      .def_readonly("newton_steps", &CareSolution::newton_steps, "Newton-Kleinman refinements")
      .def("__repr__", [](const CareSolution& s) {
        return "<CareSolution n=" + std::to_string(s.X.rows()) +
               " residual=" + std::to_string(s.residual) + ">";
      });
  m.def(
      "care",
      [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
         const Eigen::MatrixXd& R) { return care(A, B, Q, R); },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), unlocked,
      "Solves A^T X + X A - X B R^-1 B^T X + Q = 0 for the stabilizing X (Laub's Schur method "
      "with balancing and Newton refinement).\n\nRaises InvalidArgument for sizes, non-finite "
      "entries or an R that is not definite; CareError when no stabilizing solution exists.");
  m.def("care_residual", &care_residual, py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"),
        py::arg("X"), unlocked, "Normalized residual of the CARE at X.");
  py::class_<DareSolution>(m, "DareSolution", "Stabilizing solution of the DARE")
      .def_readonly("X", &DareSolution::X, "Stabilizing solution, symmetric")
      .def_readonly("K", &DareSolution::K, "(R + B^T X B)^-1 (B^T X A + N^T): u[k] = -K x[k]")
      .def_readonly("closed_loop_poles", &DareSolution::closed_loop_poles,
                    "eig(A - B K), inside the unit circle, sorted by modulus")
      .def_readonly("residual", &DareSolution::residual, "dare_residual() of X")
      .def_readonly("iterations", &DareSolution::iterations, "doubling and Newton steps");
  m.def(
      "dare",
      [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
         const Eigen::MatrixXd& R, const std::optional<Eigen::MatrixXd>& N) {
        return dare(A, B, Q, R, N ? *N : Eigen::MatrixXd());
      },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), py::arg("N") = py::none(), unlocked,
      "Solves X = A^T X A - (A^T X B + N)(R + B^T X B)^-1 (B^T X A + N^T) + Q for the "
      "stabilizing X (SciPy's solve_discrete_are(A, B, Q, R, s=N)).\n\nRaises InvalidArgument "
      "for sizes, non-finite entries or an R that is not definite; CareError when no stabilizing "
      "solution exists.");
  m.def(
      "dare_residual",
      [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
         const Eigen::MatrixXd& R, const Eigen::MatrixXd& X,
         const std::optional<Eigen::MatrixXd>& N) {
        return dare_residual(A, B, Q, R, X, N ? *N : Eigen::MatrixXd());
      },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), py::arg("X"),
      py::arg("N") = py::none(), unlocked, "Normalized residual of the DARE at X.");
  m.def("expm", &expm, py::arg("A"), unlocked,
        "e^A by scaling and squaring with Pade approximants (Higham 2005).\n\nRaises "
        "InvalidArgument for a non-square or non-finite A, or one whose exponential overflows.");
  py::class_<SampledModel>(m, "SampledModel", "x[k+1] = Phi x[k] + Gamma u[k]")
      .def_readonly("Phi", &SampledModel::Phi)
      .def_readonly("Gamma", &SampledModel::Gamma)
      .def_readonly("T", &SampledModel::T);
  m.def("c2d", &c2d, py::arg("A"), py::arg("B"), py::arg("T"), unlocked,
        "Exact zero-order-hold discretization at period T (one exponential of [[A, B], [0, 0]] "
        "T).\n\nRaises InvalidArgument for sizes, non-finite entries or T not > 0.");
  m.def("lyap", &lyap, py::arg("A"), py::arg("Q"), unlocked,
        "Solves A X + X A^T + Q = 0 (MATLAB's convention).\n\nRaises DesignError when A and -A "
        "share an eigenvalue.");
  m.def("lyap_residual", &lyap_residual, py::arg("A"), py::arg("Q"), py::arg("X"), unlocked,
        "||A X + X A^T + Q||_F / (2 ||A||_F ||X||_F + ||Q||_F).");
  m.def("sylvester", &sylvester, py::arg("A"), py::arg("B"), py::arg("C"), unlocked,
        "Solves A X + X B = C.");

  py::class_<PlaceResult>(m, "PlaceResult", "A pole-placement gain and how well it places")
      .def_readonly("K", &PlaceResult::K, "m x n gain: A - B K has the requested poles")
      .def_readonly("requested_poles", &PlaceResult::requested_poles)
      .def_readonly("achieved_poles", &PlaceResult::achieved_poles)
      .def_readonly("max_pole_error", &PlaceResult::max_pole_error)
      .def_readonly("eigenvector_condition", &PlaceResult::eigenvector_condition)
      .def_readonly("iterations", &PlaceResult::iterations);
  m.def(
      "place",
      [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::VectorXcd& poles) {
        return place(A, B, poles);
      },
      py::arg("A"), py::arg("B"), py::arg("poles"), unlocked,
      "Robust pole placement (Kautz-Nichols-Van Dooren): K such that eig(A - B K) = poles. "
      "Complex poles come in conjugate pairs.\n\nRaises InvalidArgument for sizes or unpaired "
      "poles; DesignError when (A, B) is not controllable or the poles are missed.");

  py::class_<RegularForm>(m, "RegularForm", "(A, B) in regular form: T B = [0; B2]")
      .def_readonly("T", &RegularForm::T)
      .def_readonly("A11", &RegularForm::A11)
      .def_readonly("A12", &RegularForm::A12)
      .def_readonly("A21", &RegularForm::A21)
      .def_readonly("A22", &RegularForm::A22)
      .def_readonly("B2", &RegularForm::B2);
  m.def(
      "regular_form",
      [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return regular_form(A, B); },
      py::arg("A"), py::arg("B"), unlocked,
      "The orthogonal T (Householder QR of B) with T B = [0; B2], and T A T^T in blocks.\n\n"
      "Raises InvalidArgument when B has rank below its columns or m >= n.");
}

}  // namespace smc::python
