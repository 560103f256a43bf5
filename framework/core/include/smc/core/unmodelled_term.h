#pragma once
/// @file unmodelled_term.h
/// What holds a run off its command at the end: the term of the flown dynamics that the
/// linear model the gains were designed on does not have, read off the run's final window.

#include <smc/core/linear_model.h>
#include <smc/core/plant.h>
#include <smc/core/simulation.h>
#include <Eigen/Core>
#include <optional>

namespace smc {

/// The mean, over a window [t0, t1] of a run, of d = ẋ − A (x − x_op) − B (u − u_op), with u
/// the input acting (the trajectory's actual_<input> columns): everything the linear model
/// leaves out (nonlinearities away from the operating point, a disturbance, a truth that differs
/// from the nominal model). Its mean is exact from the run: ∫ẋ = x(t1) − x(t0).
///
/// d splits in the regular form of B (T orthogonal, T B = [0; B2]): T d = [d1; d2]. The input
/// can cancel d2 (the matched part) with −B2⁻¹ d2; nothing cancels d1 (the unmatched part), and
/// a sliding mode does not reject it.
struct UnmodelledTerm {
  Eigen::VectorXd d;          ///< n: the mean term, in each state's rate unit.
  Eigen::VectorXd unmatched;  ///< n: Tᵀ [d1; 0], the part outside the range of B.
  Eigen::VectorXd input;  ///< m: −B2⁻¹ d2 mapped back to the inputs: the input that cancels
                          ///< the matched part, in the inputs' units.
  double unmatched_share = 0.0;  ///< ‖d1‖ / ‖d‖ in [0, 1]; 0 when d = 0.
  /// max_i |d_i| / r_i, with r_i the fastest state i moves over the run (its metric
  /// `state_deviation.<x>.max_rate`): how large the term is against the motion it acts on (0
  /// when nothing moves). Near rounding (below 1e-6, say) the plant flies as its linear model, and
  /// an offset is the controller's own.
  double relative_size = 0.0;
  double window = 0.0;  ///< t1 − t0, the span averaged over.
};

/// The unmodelled term over the rows of `result`'s trajectory in its final window
/// (Metrics::final_window_start on).
/// @returns none when fewer than two logged rows fall in the window (a run logged without its
///          trajectory) or the window has no length.
/// @throws InvalidArgument when the model's sizes disagree with the operating point, or the
///         trajectory lacks a state or an actual_<input> column of the model's names.
std::optional<UnmodelledTerm> unmodelled_term(const LinearModel& model,
                                              const OperatingPoint& operating_point,
                                              const SimulationResult& result);

}  // namespace smc
