#pragma once
/// @file controller.h
/// Sampled controllers: at each sample instant they map the measured state x and the command r
/// to the commanded input u and the sliding variable s. Between samples u is held (ZOH).

#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <Eigen/Core>
#include <memory>
#include <string>

namespace smc {

/// Where the nonlinear term of the law acts.
enum class NonlinearOn {
  kState,  ///< On the measured state x (the paper's Eq. 21): s = G x.
  kError,  ///< On the deviation from the commanded steady state: s = G (x − X_ss r).
};

/// A sampled state-feedback controller. Not thread-safe: one instance per simulation.
class Controller {
 public:
  virtual ~Controller() = default;

  virtual Eigen::Index num_states() const = 0;
  virtual Eigen::Index num_inputs() const = 0;
  virtual Eigen::Index num_commands() const = 0;  ///< p, the size of r.
  virtual Eigen::Index num_sliding() const = 0;   ///< Size of s.

  /// One-line description for reports.
  virtual std::string describe() const = 0;

  /// Computes u and s at a sample instant and advances any internal state over the control
  /// period `Ts`. Sizes must match (unchecked, for speed). Must not allocate.
  virtual void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& r, double Ts,
                      Eigen::Ref<Eigen::VectorXd> u, Eigen::Ref<Eigen::VectorXd> s) = 0;

  /// Clears internal state before a new run.
  virtual void reset() = 0;
};

/// Gains of a designed sliding-mode controller u = L x + F r + W ψ(s), s = G e.
struct SlidingModeGains {
  Eigen::MatrixXd L;     ///< m×n linear part, (G B)⁻¹ (Φ G − G A).
  Eigen::MatrixXd F;     ///< m×p feedforward (Eq. 27); m×0 without a command.
  Eigen::MatrixXd G;     ///< m×n surface.
  Eigen::MatrixXd W;     ///< m×m, (G B)⁻¹.
  Eigen::MatrixXd X_ss;  ///< n×p steady state per unit command (for NonlinearOn::kError).
};

/// Composes gains, a reaching law and a smoothing into a controller.
/// @throws InvalidArgument for inconsistent sizes or non-finite gains.
std::unique_ptr<Controller> make_sliding_mode_controller(SlidingModeGains gains,
                                                         std::unique_ptr<ReachingLaw> law,
                                                         std::unique_ptr<Smoothing> smoothing,
                                                         NonlinearOn on);

/// Gains flown exactly as given: u = L x + F r + ρ g(‖M e‖) N e, e = x or x − X_ss r, with
/// g the smoothing's unit gain (1 / (‖·‖ + δ) for the paper's Eq. 23). s = M e.
struct FixedGains {
  Eigen::MatrixXd L;     ///< m×n.
  Eigen::MatrixXd M;     ///< k×n.
  Eigen::MatrixXd N;     ///< m×n.
  Eigen::MatrixXd F;     ///< m×p.
  double rho = 0.0;      ///< ≥ 0.
  Eigen::MatrixXd X_ss;  ///< n×p, for NonlinearOn::kError; may be empty otherwise.
};

/// @throws InvalidArgument for inconsistent sizes, non-finite gains or ρ < 0.
std::unique_ptr<Controller> make_fixed_gain_controller(FixedGains gains,
                                                       std::unique_ptr<Smoothing> smoothing,
                                                       NonlinearOn on);

}  // namespace smc
