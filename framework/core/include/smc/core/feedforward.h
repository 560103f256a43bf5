#pragma once
/// @file feedforward.h
/// Broussard's command-generator-tracker feedforward (the paper's Eq. 27).

#include <Eigen/Core>

namespace smc {

/// F_F = Ω22 − L Ω12 with [Ω11 Ω12; Ω21 Ω22] = [A B; H 0]⁺ (the inverse when square).
struct Feedforward {
  Eigen::MatrixXd F;     ///< m×p: u_ff = F r for a constant command r of the p outputs.
  Eigen::MatrixXd H;     ///< p×n output selection.
  Eigen::MatrixXd x_ss;  ///< n×p steady state per unit command (Ω12).
  Eigen::MatrixXd u_ss;  ///< m×p steady input per unit command (Ω22).
  bool square = false;   ///< [A B; H 0] was square and inverted exactly.
  double residual = 0.0;  ///< ‖[A B; H 0][Ω12; Ω22] − [0; I]‖_F: 0 when the command is holdable.
};

/// Computes the feedforward of the linear law L for outputs y = H x.
/// @throws InvalidArgument for sizes or non-finite entries.
/// @throws DesignError (stage kFeedforward) when the outputs cannot be held at a constant value
///         (a transmission zero at s = 0, residual above 1e-8), naming the outputs' count and
///         the residual.
Feedforward command_generator_feedforward(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                          const Eigen::MatrixXd& H, const Eigen::MatrixXd& L);

}  // namespace smc
