#pragma once
/// @file controller.h
/// Sampled controllers: at each sample instant they map the measured state x and the command r
/// to the commanded input u and the sliding variable s. Between samples u is held (ZOH).

#include <smc/core/code_model.h>
#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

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

  /// Output feedback: the simulator flies the controller on an estimate x̂ and tells it, once
  /// before every run, what the sensors measure (y = C x; an empty C under full-state feedback). A
  /// controller that integrates a tracked output (integral action) integrates the reading of an
  /// output the sensors measure, so that an estimator's bias under model error does not become the
  /// output's offset. Default: ignored. May allocate.
  virtual void bind_sensors(const Eigen::MatrixXd& /*C*/) {}

  /// The sensors' last reading y, before each sample() of an output-feedback run (after
  /// bind_sensors()). Default: ignored. Must not allocate.
  virtual void sensed(const Eigen::Ref<const Eigen::VectorXd>& /*y*/) {}

  /// The controller as `smc codegen` generates it: its gains, its law and smoothing, its
  /// memory. Default: refused, naming the controller. Does not throw.
  virtual CodeModel code_model() const {
    return CodeModel::refused("controller", describe() + ": this controller has no code generator");
  }
};

/// Gains of a designed sliding-mode controller, acting on deviations from an operating point:
/// u = u_op + L x̃ + F r̃ + W ψ(s), x̃ = x − x_op, r̃ = r − r_op, s = G e with e = x̃ or
/// x̃ − X_ss r̃. An empty offset is zero (and costs nothing).
struct SlidingModeGains {
  Eigen::MatrixXd L;     ///< m×n linear part, (G B)⁻¹ (Φ G − G A).
  Eigen::MatrixXd F;     ///< m×p feedforward (Eq. 27); m×0 without a command.
  Eigen::MatrixXd G;     ///< m×n surface.
  Eigen::MatrixXd W;     ///< m×m, (G B)⁻¹.
  Eigen::MatrixXd X_ss;  ///< n×p steady state per unit command (for NonlinearOn::kError).
  Eigen::VectorXd x_op;  ///< n: the operating state; empty for 0.
  Eigen::VectorXd u_op;  ///< m: the operating input; empty for 0.
  Eigen::VectorXd r_op;  ///< p: the command at the operating point (x_op of the tracked
                         ///< states); empty for 0.
};

/// What a gain schedule is indexed by.
enum class ScheduleOn {
  kState,      ///< The measured value of one state.
  kReference,  ///< The command r of the first tracked output.
};

/// Sliding-mode gains designed at several values of a scheduling variable σ. Between two
/// design points every gain and offset is interpolated linearly in σ, (1 − w) P_k + w P_k+1;
/// outside the range the nearest point's gains are held. One point is the unscheduled
/// controller.
struct GainSchedule {
  ScheduleOn on = ScheduleOn::kState;
  Eigen::Index state = 0;               ///< The state σ is (ScheduleOn::kState).
  std::vector<double> sigma;            ///< Strictly increasing, finite; one per point.
  std::vector<SlidingModeGains> gains;  ///< One per point, all of the same sizes.
};

/// Composes gains, a reaching law and a smoothing into a controller.
/// @throws InvalidArgument for inconsistent sizes or non-finite gains.
std::unique_ptr<Controller> make_sliding_mode_controller(SlidingModeGains gains,
                                                         std::unique_ptr<ReachingLaw> law,
                                                         std::unique_ptr<Smoothing> smoothing,
                                                         NonlinearOn on);

/// Composes a gain schedule, a reaching law and a smoothing into a controller that
/// interpolates its gains at every sample. With one point it is make_sliding_mode_controller.
/// @throws InvalidArgument for no points, σ not strictly increasing or non-finite, gains of
///         different sizes, a scheduling state out of range, or ScheduleOn::kReference
///         without a command.
std::unique_ptr<Controller> make_scheduled_controller(GainSchedule schedule,
                                                      std::unique_ptr<ReachingLaw> law,
                                                      std::unique_ptr<Smoothing> smoothing,
                                                      NonlinearOn on);

/// Gains flown exactly as given, on deviations from an operating point:
/// u = u_op + L x̃ + F r̃ + ρ g(‖M e‖) N e, x̃ = x − x_op, r̃ = r − r_op, e = x̃ or
/// x̃ − X_ss r̃, with g the smoothing's unit gain (1 / (‖·‖ + δ) for the paper's Eq. 23).
/// s = M e.
struct FixedGains {
  Eigen::MatrixXd L;     ///< m×n.
  Eigen::MatrixXd M;     ///< k×n.
  Eigen::MatrixXd N;     ///< m×n.
  Eigen::MatrixXd F;     ///< m×p.
  double rho = 0.0;      ///< ≥ 0.
  Eigen::MatrixXd X_ss;  ///< n×p, for NonlinearOn::kError; may be empty otherwise.
  Eigen::VectorXd x_op;  ///< n; empty for 0.
  Eigen::VectorXd u_op;  ///< m; empty for 0.
  Eigen::VectorXd r_op;  ///< p; empty for 0.
};

/// @throws InvalidArgument for inconsistent sizes, non-finite gains or ρ < 0.
std::unique_ptr<Controller> make_fixed_gain_controller(FixedGains gains,
                                                       std::unique_ptr<Smoothing> smoothing,
                                                       NonlinearOn on);

}  // namespace smc
