#pragma once
/// @file unit_vector_law.h
/// The Ryan-Corless unit-vector control law of the paper (Eqs. 15-20).

#include <smc/linalg/regular_form.h>
#include <Eigen/Core>

namespace smc {

/// Gains of u = L x + ρ N x / (‖M x‖ + δ).
struct UnitVectorGains {
  Eigen::MatrixXd Lambda1;       ///< A11 − A12 K, the sliding dynamics.
  Eigen::MatrixXd Lambda2;       ///< K Λ1 + A21 − A22 K.
  Eigen::MatrixXd Lambda3;       ///< K A12 + A22.
  Eigen::MatrixXd Lambda3_star;  ///< Desired reaching dynamics ṡ = Λ3* s (Hurwitz).
  Eigen::MatrixXd Theta;         ///< B2⁻¹ [Λ2  Λ3 − Λ3*].
  Eigen::MatrixXd T2;            ///< [I 0; K I].
  Eigen::MatrixXd P1;            ///< P1 Λ3* + Λ3*ᵀ P1 + I = 0, symmetric positive definite.
  Eigen::MatrixXd L;             ///< −Θ T2 T (m×n), the linear part.
  Eigen::MatrixXd M;             ///< [0 P1] T2 T = P1 G (m×n), the unit-vector denominator.
  Eigen::MatrixXd N;             ///< −B2⁻¹ M (m×n), the unit-vector direction.
  double lyapunov_residual = 0;  ///< lyap_residual of P1.
};

/// The one check of Λ3*: square, finite and Hurwitz.
/// @throws ParameterError ("unit_vector", "lambda") naming its eigenvalues otherwise.
void check_reaching_dynamics(const Eigen::MatrixXd& Lambda3_star);

/// Synthesizes the unit-vector law for the surface q2 = −K q1 of `rf`.
/// @param Lambda3_star m×m Hurwitz matrix (diagonal per sliding variable or full).
/// @throws InvalidArgument for a K of the wrong size or non-finite.
/// @throws ParameterError for a Λ3* that is not m×m, finite and Hurwitz.
UnitVectorGains unit_vector_law(const linalg::RegularForm& rf, const Eigen::MatrixXd& K,
                                const Eigen::MatrixXd& Lambda3_star);

/// ‖G (A + B L) − Λ3* G‖_F / (‖G‖_F (‖A‖_F + ‖B L‖_F)): zero for a correct synthesis, since the
/// linear part alone makes ṡ = Λ3* s.
double reaching_identity_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                  const Eigen::MatrixXd& G, const Eigen::MatrixXd& L,
                                  const Eigen::MatrixXd& Lambda3_star);

}  // namespace smc
