#pragma once
/// @file integral_action.h
/// Integral action for tracking (Edwards & Spurgeon 1998, §4.2.2): the plant augmented with
/// the integral of the tracking error, ẋ_r = r − H x, and the surface designed on the
/// augmented system. At rest ẋ_r = 0 forces H x = r, so that a constant disturbance, matched
/// or not, or an unmodelled constant force such as gravity leaves no steady-state error.

#include <smc/core/controller.h>
#include <smc/core/linear_model.h>
#include <smc/core/uncertainty.h>
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace smc {

/// The limits of a plant's inputs, as PlantInfo gives them: empty, or one per input (±inf
/// for none).
struct InputLimits {
  std::vector<double> min;
  std::vector<double> max;
};

/// What a design with integral action adds: the tracked outputs whose error is integrated.
struct IntegralAction {
  Eigen::MatrixXd H;   ///< p×n: the tracked outputs y = H x of the plant.
  LinearModel plant;   ///< The plant's own model; the design's is the augmented one.
  InputLimits limits;  ///< Anti-windup: the integrals hold while a command is beyond them.
};

/// The model of [x_r; x]: [0 −H; 0 A], [0; B], the p integral states first, named
/// "int_<output>" after `outputs` (one per row of H).
/// @throws InvalidArgument for sizes that do not fit `plant`, or a plant that already has a
///         state of such a name.
LinearModel integral_augmented(const LinearModel& plant, const Eigen::MatrixXd& H,
                               const std::vector<std::string>& outputs);

/// The same for the tracked outputs of `plant` named by `outputs` (y = H x selects them).
/// @throws InvalidArgument for a name that is not a state of `plant`, or as above.
LinearModel integral_augmented(const LinearModel& plant, const std::vector<std::string>& outputs);

/// H (p×n) of the outputs y = H x that are the states named by `outputs`.
/// @throws InvalidArgument for a name that is not a state of `model`.
Eigen::MatrixXd output_matrix(const LinearModel& model, const std::vector<std::string>& outputs);

/// The bounds of the plant lifted onto the augmented model: ΔA, ΔB and C with zero rows (and
/// columns) for the p integral states; v_max and w_max unchanged.
UncertaintyBounds integral_augmented(const UncertaintyBounds& bounds, Eigen::Index p);

/// Whether the integrals of y = H x can be driven: rank [A B; H 0] = n + p, i.e. p ≤ m and no
/// transmission zero at s = 0 from u to y. Returns the reason when not, empty when they can.
std::string integral_action_refusal(const LinearModel& plant, const Eigen::MatrixXd& H);

/// The controller of a design with integral action: keeps x_r (from 0), flies `inner` (gains
/// designed on the augmented model, n + p states) on [x_r; x], and after each sample advances
/// x_r by forward Euler over the control period, x_r += Ts (r − H x), unless that would push
/// a command already beyond its limit further out (conditional integration: the integrals do
/// not wind up while the inputs saturate, and unwind as soon as the error turns). Which way a
/// step pushes u is read from `L_r` (m×p, the gains' columns on x_r); without it, any command
/// beyond its limit holds the integrals. Takes the plant's n states; allocation-free per
/// sample.
/// @throws InvalidArgument when `inner` does not have n + p states or p commands, for H or
///         L_r with non-finite entries or L_r of the wrong size, or limits that are neither
///         empty nor one per input.
std::unique_ptr<Controller> make_integral_action_controller(const Eigen::MatrixXd& H,
                                                            std::unique_ptr<Controller> inner,
                                                            const InputLimits& limits = {},
                                                            const Eigen::MatrixXd& L_r = {});

}  // namespace smc
