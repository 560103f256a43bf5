#pragma once
/// @file error.h
/// The exception family of smc. Every error message names the problem and the fix.

#include <stdexcept>
#include <string>
#include <utility>

namespace smc {

/// Base of every error smc throws on purpose. Catch this to report any smc failure.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A matrix, vector or option handed to an algorithm is malformed: wrong size, non-finite,
/// not symmetric, not definite, rank deficient. The message names the argument.
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// A named parameter of a component (or plant) is missing, of the wrong kind or out of range.
/// `component()` and `parameter()` name it; `detail()` is the message without the names, so a
/// configuration reader can put the file location of that parameter in front of it.
class ParameterError : public InvalidArgument {
 public:
  ParameterError(std::string component, std::string parameter, const std::string& detail)
      : InvalidArgument(component + "." + parameter + ": " + detail),
        component_(std::move(component)),
        parameter_(std::move(parameter)),
        detail_(detail) {}
  const std::string& component() const noexcept { return component_; }
  const std::string& parameter() const noexcept { return parameter_; }
  const std::string& detail() const noexcept { return detail_; }

 private:
  std::string component_;
  std::string parameter_;
  std::string detail_;
};

/// A parameter name the component (or plant) does not have: a typo or a key of another
/// component, not a bad value.
class UnknownParameterError : public ParameterError {
 public:
  using ParameterError::ParameterError;
};

/// A parameter given a value of a kind it does not take (a string for a number, a list for a
/// scalar). `requirement()` is what it takes ("parameter 'rho' of 'unit_vector' must be a
/// scalar"), so that a configuration reader can end the message with what the user wrote.
class ParameterKindError : public ParameterError {
 public:
  ParameterKindError(std::string component, std::string parameter, std::string requirement,
                     const std::string& given)
      : ParameterError(std::move(component), std::move(parameter), requirement + ", got " + given),
        requirement_(std::move(requirement)) {}
  const std::string& requirement() const noexcept { return requirement_; }

 private:
  std::string requirement_;
};

/// A configuration file or `--set` override is invalid. The message carries
/// `file:line:column` where the value came from.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// A configuration key that nothing reads (a typo, or a key of another law or kind), or an
/// `--unset` of a key that is not there. Studies stop on it rather than report a failed run.
class UnknownKeyError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

/// A design step failed for a reason of control theory (uncontrollable pair, non-Hurwitz
/// `Λ3*`, unreachable pole set), not of input syntax. `stage()` says which step failed, so that
/// a configuration reader can locate the error at the section that feeds that step.
class DesignError : public Error {
 public:
  enum class Stage {
    kNone,         ///< Not a step of a design: a linear-algebra routine called on its own.
    kTrim,         ///< No equilibrium at the operating point asked for ([plant.trim]).
    kSurface,      ///< The sliding surface (the designer: pole placement, LQR, ...).
    kLaw,          ///< The reaching law's design for that surface (its gains, Φ, L).
    kUncertainty,  ///< The declared uncertainty (ΔB so large it can cancel the control).
    kFeedforward,  ///< The command feedforward of the tracked outputs.
    kEstimator,    ///< The state estimator's gains (an unobservable pair, rank C B < m, ...).
  };
  /// A failure of step `stage`; `what` is the whole message.
  DesignError(Stage stage, const std::string& what) : Error(what), stage_(stage) {}
  /// A failure outside a design (Stage::kNone): the design that called the routine sets the
  /// stage when it passes the error on.
  explicit DesignError(const std::string& what) : DesignError(Stage::kNone, what) {}
  Stage stage() const noexcept { return stage_; }

 private:
  Stage stage_;
};

/// The continuous algebraic Riccati equation could not be solved. `kind()` says why.
class CareError : public Error {
 public:
  enum class Kind {
    kUnstabilizable,  ///< (A, B) has an unstable mode that B cannot reach.
    kImaginaryAxis,   ///< The Hamiltonian has eigenvalues on the imaginary axis.
    kSingularU11,     ///< The stable invariant subspace is not a graph: U11 singular.
    kNotConverged,    ///< Newton refinement did not reach the residual bound.
  };
  CareError(Kind kind, const std::string& what) : Error(what), kind_(kind) {}
  Kind kind() const noexcept { return kind_; }

 private:
  Kind kind_;
};

/// A plant plugin could not be found, loaded or trusted. `kind()` says which check failed.
class PluginError : public Error {
 public:
  enum class Kind {
    kNotFound,      ///< No plugin of that name on the search path.
    kNotALibrary,   ///< Not a regular file, or not a complete shared object of this machine.
    kLoadFailed,    ///< The dynamic loader refused the file.
    kNotAPlugin,    ///< The library exports no smc ABI record or factory.
    kAbiMismatch,   ///< The ABI record differs from the host's.
    kFactoryThrew,  ///< The plugin's factory or configure threw.
    kBadMetadata,   ///< Names, dimensions or parameters are inconsistent.
    kNonFinite,     ///< The nominal model has NaN or Inf entries.
  };
  PluginError(Kind kind, const std::string& what) : Error(what), kind_(kind) {}
  Kind kind() const noexcept { return kind_; }

 private:
  Kind kind_;
};

/// Code generation (`smc codegen`) or its software-in-the-loop flight failed. `kind()` says why.
class CodegenError : public Error {
 public:
  enum class Kind {
    kNotGenerated,   ///< A part of the controller has no code generator (the message says which).
    kBadOptions,     ///< A prefix that is not a C identifier, an unknown precision, ...
    kNoCompiler,     ///< No C compiler to build the generated code in the loop.
    kCompileFailed,  ///< The generated code did not compile (the compiler's words follow).
    kBadDirectory,   ///< A folder that holds no generated controller, or one of another job.
  };
  CodegenError(Kind kind, const std::string& what) : Error(what), kind_(kind) {}
  Kind kind() const noexcept { return kind_; }

 private:
  Kind kind_;
};

}  // namespace smc
