#pragma once
/// @file plant.h
/// The Plant interface every plant plugin implements.
///
/// Contract for implementers (the protected `do_*` functions):
/// - `do_info` describes the plant as configured: state and input names must be unique and
///   non-empty, units (if given) have one entry per state or input.
/// - `do_parameters` lists every parameter with its kind; a parameter without a default is
///   required. `do_configure` receives every parameter resolved (defaults filled in) and may
///   throw smc::InvalidArgument (or any std::exception) to refuse a value.
/// - `do_linear_model` returns the nominal model (finite, of the dimensions of `do_info`). It is
///   optional: by default the truth model is linearized numerically (central differences) about
///   `do_operating_point`, which defaults to x = 0, u = 0.
/// - `do_actual_inputs` is optional: the inputs as they act on the plant after its actuators and
///   limits, for plots and the saturation metric. By default u clamped to the input limits of
///   `do_info` (none by default).
/// - `do_derivatives` writes ẋ = f(t, x, u) into `dx`: the truth model, with actuators,
///   saturations and perturbations. It may assume x and u have the sizes of `do_info` and
///   finite entries. It must not allocate, keep references, or change the plant: it is
///   `const` and may be called from several threads on one instance at once.
///
/// The public functions (non-virtual interface) check what the caller hands in and what the
/// implementation hands back, so that a broken plugin is caught at the boundary.

#include <smc/base/export.h>
#include <smc/core/linear_model.h>
#include <smc/core/parameters.h>
#include <Eigen/Core>
#include <string>
#include <vector>

namespace smc {

/// Descriptive metadata of a plant.
struct PlantInfo {
  std::string name;         ///< Identifier, equal to the plugin file's stem.
  std::string version;      ///< Version of the plant model, e.g. "1.0.0".
  std::string description;  ///< One line for listings.
  std::vector<std::string> state_names;
  std::vector<std::string> state_units;  ///< Empty, or one per state.
  std::vector<std::string> input_names;
  std::vector<std::string> input_units;  ///< Empty, or one per input.
  std::vector<double> input_min;         ///< Empty, or one lower limit per input (-inf: none).
  std::vector<double> input_max;         ///< Empty, or one upper limit per input (+inf: none).
  /// True when linear_model() is the exact Jacobian of derivatives() at the operating point, as
  /// configured: `smc plugins --check` then fails on a mismatch. False (the default) for a
  /// nominal model that leaves things out on purpose (friction, a perturbation): a mismatch is
  /// then a warning with its size.
  bool linear_model_is_jacobian = false;
};

/// An equilibrium (or trim) point of the truth model: f(t, x, u) ≈ 0.
struct OperatingPoint {
  Eigen::VectorXd x;
  Eigen::VectorXd u;
};

/// Checks a PlantInfo for empty or duplicate names and unit counts.
/// @throws InvalidArgument naming the problem.
SMC_API void validate(const PlantInfo& info);

/// A plant: metadata, parameters, a nominal linear model and the truth dynamics.
class SMC_API Plant {
 public:
  virtual ~Plant();
  Plant() = default;
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  /// The plant's metadata as configured. @throws InvalidArgument if it is inconsistent.
  PlantInfo info() const;

  /// The parameters the plant accepts, with defaults.
  std::vector<ParameterSpec> parameters() const { return do_parameters(); }

  /// Resolves `given` against parameters() and configures the plant.
  /// @throws InvalidArgument for unknown, mistyped, non-finite or missing parameters, or
  ///         whatever the plant's own validation throws.
  void configure(const ParameterSet& given);

  /// True once configure() has succeeded.
  bool configured() const { return configured_; }

  /// The resolved parameter values of the last configure().
  const ParameterSet& parameter_values() const { return resolved_; }

  /// Nominal model with names from info().
  /// @throws InvalidArgument if unconfigured, non-finite, or inconsistent with info().
  LinearModel linear_model() const;

  Eigen::Index num_states() const { return n_; }
  Eigen::Index num_inputs() const { return m_; }

  /// The point the nominal model is linearized about (x = 0, u = 0 unless the plant says).
  /// @throws InvalidArgument if unconfigured or of the wrong sizes.
  OperatingPoint operating_point() const;

  /// The inputs as they act on the plant (after actuators and limits), written to `actual`.
  /// Sizes are checked (InvalidArgument); values are not.
  /// Inline, like derivatives(): a simulation calls it at every step.
  void actual_inputs(const Eigen::Ref<const Eigen::VectorXd>& x,
                     const Eigen::Ref<const Eigen::VectorXd>& u,
                     Eigen::Ref<Eigen::VectorXd> actual) const {
    if (!configured_ || x.size() != n_ || u.size() != m_ || actual.size() != m_) [[unlikely]] {
      refuse_call("actual_inputs", "actual", m_, x.size(), u.size(), actual.size());
    }
    do_actual_inputs(x, u, actual);
  }

  /// ẋ = f(t, x, u). Sizes are checked (InvalidArgument); values are not, for speed. Inline: an
  /// integrator calls it several times a step, and a call into the shared library for the
  /// checks cost 4% of a simulation.
  void derivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                   const Eigen::Ref<const Eigen::VectorXd>& u,
                   Eigen::Ref<Eigen::VectorXd> dx) const {
    if (!configured_ || x.size() != n_ || u.size() != m_ || dx.size() != n_) [[unlikely]] {
      refuse_call("derivatives", "dx", n_, x.size(), u.size(), dx.size());
    }
    do_derivatives(t, x, u, dx);
  }

  /// One classic RK4 step of the truth model from t0 to t1 with u held, done by the plant
  /// itself (see rk4_step.h): x ← x + (h/6)(k1 + 2 k2 + 2 k3 + k4), h = t1 − t0, with the
  /// stages at t0, t0 + h/2, t0 + h/2 and t1. Returns false, with x untouched, when the plant
  /// has no step of its own; the caller then integrates through derivatives(). A plant's own
  /// step agrees with that to rounding. Sizes are checked (InvalidArgument).
  bool rk4_step(double t0, double t1, const Eigen::VectorXd& u, Eigen::VectorXd& x) const {
    if (!configured_ || x.size() != n_ || u.size() != m_) [[unlikely]] {
      refuse_call("rk4_step", "x", n_, x.size(), u.size(), x.size());
    }
    return do_rk4_step(t0, t1, u.data(), x.data());
  }

 protected:
  virtual PlantInfo do_info() const = 0;
  virtual std::vector<ParameterSpec> do_parameters() const { return {}; }
  virtual void do_configure(const ParameterSet& /*resolved*/) {}
  virtual LinearModel do_linear_model() const;
  virtual OperatingPoint do_operating_point() const;
  virtual void do_actual_inputs(const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& u,
                                Eigen::Ref<Eigen::VectorXd> actual) const;
  virtual void do_derivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                              const Eigen::Ref<const Eigen::VectorXd>& u,
                              Eigen::Ref<Eigen::VectorXd> dx) const = 0;
  /// Optional: one RK4 step of do_derivatives with u (num_inputs() entries) held, x
  /// (num_states() entries) advanced in place; false (the default) when not provided. Override
  /// it with SMC_PLANT_RK4_STEP (rk4_step.h), which inlines do_derivatives into the step.
  virtual bool do_rk4_step(double /*t0*/, double /*t1*/, const double* /*u*/, double* /*x*/) const {
    return false;
  }

 private:
  // Throws the InvalidArgument of a call `what` on an unconfigured plant or with wrong sizes
  // (`out` is the output argument, which should have `out_size` entries).
  [[noreturn]] void refuse_call(const char* what, const char* out, Eigen::Index out_size,
                                Eigen::Index x, Eigen::Index u, Eigen::Index got_out) const;

  bool configured_ = false;
  ParameterSet resolved_;
  Eigen::Index n_ = 0;
  Eigen::Index m_ = 0;
  Eigen::VectorXd input_min_;  // Resolved limits (±inf where none), cached by configure().
  Eigen::VectorXd input_max_;
};

}  // namespace smc
