#pragma once
/// @file estimator.h
/// Output feedback: what the sensors measure, y = C x + v, and the estimators that rebuild the
/// state the controller feeds back from it. The simulator measures y at the sensor rate, runs
/// the estimator at every control instant and hands the controller x̂ instead of x.

#include <smc/core/code_model.h>
#include <smc/core/component.h>
#include <smc/core/linear_model.h>
#include <smc/core/perturbation.h>
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace smc {

/// The sensors: y = C (x + w) + bias + v, with w the per-state noise of
/// SimulationOptions::noise (when given) and v the per-output `noise` here (same process as
/// MeasurementNoise, with one entry of std and bias per output). An empty C means full-state
/// feedback (no estimator; the controller sees x + w as before).
struct Measurement {
  Eigen::MatrixXd C;               ///< q×n, q ≥ 1; empty: the full state is fed back.
  std::vector<std::string> names;  ///< q output names, unique (y1..yq when built from C).
  /// v: per output (std and bias of size q). Its `seed` is not used: every noise of a run
  /// draws from SimulationOptions::noise.seed, the outputs' from a stream of its own (the seed
  /// mixed by SplitMix64), so that one seed re-flies a noisy run whole.
  MeasurementNoise noise;
  /// Sensor sample period, a multiple of the control period; 0: the control period. Between
  /// two sensor samples the estimator predicts on the model alone.
  double period = 0.0;
  bool active() const { return C.size() > 0; }
};

/// @throws InvalidArgument naming the field: C without n columns or non-finite, names not q
///         unique, bad noise (validate(MeasurementNoise, q)), a negative or non-finite period.
void validate(const Measurement& measurement, Eigen::Index num_states);

/// A state estimator of a sampled loop. Not thread-safe: one instance per simulation.
///
/// At each control instant t_k the simulator calls sample() with the input u_{k−1} the plant
/// received over [t_{k−1}, t_k) (the held command, as the controller computed it; with a
/// computation delay the one that arrived; u_op before the first) and
/// the measured outputs y_k, and the estimator writes x̂_k, the estimate at t_k (a current
/// estimator: y_k is used at once). States and outputs are the plant's own (absolute), not
/// deviations.
class Estimator {
 public:
  virtual ~Estimator() = default;

  virtual Eigen::Index num_states() const = 0;   ///< n.
  virtual Eigen::Index num_inputs() const = 0;   ///< m.
  virtual Eigen::Index num_outputs() const = 0;  ///< q, the size of y.

  /// Signals it reconstructs besides the state (the fault estimates of a sliding-mode
  /// observer), one name each ("fault_<input>"): logged as trajectory columns. Default none.
  virtual std::vector<std::string> signal_names() const { return {}; }

  /// One-line description for reports.
  virtual std::string describe() const = 0;

  /// Clears internal state and starts from the estimate x̂(0) = `x0` (size n).
  virtual void reset(const Eigen::Ref<const Eigen::VectorXd>& x0) = 0;

  /// One control instant. `fresh` is false between sensor samples: `y` is then the last
  /// reading and the estimator predicts only. `Ts` is the control period. Writes x̂_k into
  /// `x_hat` (size n) and the signals into `signals` (size signal_names().size()). Sizes are
  /// unchecked, for speed. Must not allocate.
  virtual void sample(const Eigen::Ref<const Eigen::VectorXd>& y, bool fresh,
                      const Eigen::Ref<const Eigen::VectorXd>& u, double Ts,
                      Eigen::Ref<Eigen::VectorXd> x_hat, Eigen::Ref<Eigen::VectorXd> signals) = 0;

  /// The estimator as `smc codegen` generates it: its kind, the constants that re-create its
  /// arithmetic sample by sample, and its memory (see CodeModel). Default: refused, naming the
  /// estimator by describe(). Does not throw.
  virtual CodeModel code_model() const {
    return CodeModel::refused("estimator", describe() + ": this estimator has no code generator");
  }
};

/// What an estimator is designed from: the nominal model (on deviations from the operating
/// point), the sensors and the rate it runs at.
struct EstimatorContext {
  LinearModel model;  ///< ẋ̃ = A x̃ + B ũ, x̃ = x − x_op, ũ = u − u_op.
  Eigen::MatrixXd C;  ///< q×n: y = C x.
  std::vector<std::string> output_names;
  Eigen::VectorXd x_op;        ///< n: the operating state (zeros for none).
  Eigen::VectorXd u_op;        ///< m: the operating input (zeros for none).
  double period = 0.0;         ///< The control period T, > 0: the estimator runs every T.
  double sensor_period = 0.0;  ///< The sensor period, a multiple of T.
  /// Per output: the standard deviation of the sensor noise per sample (Measurement::noise and
  /// the state noise seen through C), a default for a Kalman filter's R; zeros when noiseless.
  Eigen::VectorXd noise_std;
};

/// An estimator as a component (one file in framework/estimation/src/estimators/).
using EstimatorComponent = Component<std::unique_ptr<Estimator>, const EstimatorContext&>;

}  // namespace smc
