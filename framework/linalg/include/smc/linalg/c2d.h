#pragma once
/// @file c2d.h
/// Zero-order-hold discretization of ẋ = A x + B u at a sample period T.

#include <Eigen/Core>

namespace smc::linalg {

/// The sampled model x[k+1] = Phi x[k] + Gamma u[k] of ẋ = A x + B u with u held over each
/// period: Phi = e^{A T}, Gamma = ∫₀ᵀ e^{A t} dt B.
struct SampledModel {
  Eigen::MatrixXd Phi;    ///< n×n.
  Eigen::MatrixXd Gamma;  ///< n×m.
  double T = 0.0;         ///< The sample period.
};

/// Exact ZOH discretization from one exponential of the augmented matrix
/// [[A, B], [0, 0]] T (Van Loan 1978): its top blocks are [Phi, Gamma].
/// @throws InvalidArgument for sizes that disagree, non-finite entries, or T not finite and > 0.
SampledModel c2d(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T);

}  // namespace smc::linalg
