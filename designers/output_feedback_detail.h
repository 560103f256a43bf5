#pragma once
// What the output_feedback designer (output_feedback/) takes from the construction
// (output_feedback_surface.cc, output_feedback_poles.cc): messages, checks and the pole
// bookkeeping shared by them.

#include <smc/linalg/regular_form.h>
#include <Eigen/Core>
#include <complex>
#include <random>
#include <string>
#include <vector>

namespace smc::detail::output_feedback {

std::string size_text(const Eigen::MatrixXd& M);
std::string list_text(const Eigen::VectorXcd& v);
/// max over `wanted` of the distance to a distinct nearest entry of `got`, relative to
/// max(1, |wanted|); infinity when the sizes differ.
double match_error(const Eigen::VectorXcd& wanted, const Eigen::VectorXcd& got);
/// @throws ParameterError for poles not finite, not stable, or complex without their pair.
void check_poles(const Eigen::VectorXcd& poles);
/// @throws ParameterError for an empty, non-finite, too tall or rank-deficient C.
void check_output_matrix(const Eigen::MatrixXd& C);
/// max(1, |z|): the scale a pole's tolerances are relative to.
double scale_of(std::complex<double> z);
/// The poles as items of one real pole or one conjugate pair, in the order given.
/// @throws ParameterError for a complex pole without its conjugate.
std::vector<std::vector<std::complex<double>>> pole_items(const Eigen::VectorXcd& poles);
/// The poles split into the `first` placed through L and the rest placed through K, whole
/// conjugate pairs kept together (output_feedback_poles.cc).
void split_poles(const Eigen::VectorXcd& poles, Eigen::Index first, Eigen::VectorXcd* to_L,
                 Eigen::VectorXcd* to_K);
/// Another L with eig(A22o + L A21o) = poles, its eigenvectors drawn at random in their
/// achievable subspaces; false when the draw gives dependent eigenvectors or misses the poles.
bool random_observer_gain(const Eigen::MatrixXd& A22o, const Eigen::MatrixXd& A21o,
                          const Eigen::VectorXcd& poles, std::mt19937& gen, Eigen::MatrixXd* L);
/// A and B from a regular form: A = Tᵀ [A11 A12; A21 A22] T, B = Tᵀ [0; B2].
void plant_of(const linalg::RegularForm& rf, Eigen::MatrixXd* A, Eigen::MatrixXd* B);

}  // namespace smc::detail::output_feedback
