#pragma once
/// @file generate.h
/// The designed controller as a self-contained C99 file pair: the gains as `static const`
/// tables, a state struct for every part with memory, `PREFIX_init()` and `PREFIX_step()`. No
/// heap, no I/O, no global mutable state, no recursion; from libm only sqrt, fabs, pow and tanh
/// (their float forms in single precision), and only where a law or smoothing needs them.

#include <smc/core/code_model.h>
#include <Eigen/Core>
#include <string>
#include <vector>

namespace smc::codegen {

/// The precision of the generated arithmetic: `typedef float|double PREFIX_real`.
enum class Real { kDouble, kFloat };

/// "double" or "float".
const char* to_string(Real real);

const char* version();

/// What the generated file is named and computes in.
struct Target {
  std::string prefix = "smc_controller";  ///< A C identifier: the file stem and every symbol's.
  Real real = Real::kDouble;
};

/// Consecutive samples of the library controller from its reset: the inputs it was given and
/// the commands it returned, clamped to the input limits (one row per sample). Under full-state
/// feedback the step's inputs are x (and y is empty); under output feedback they are the
/// measured outputs y (and x is empty).
struct TestVectors {
  Eigen::MatrixXd x;       ///< samples × n (full-state feedback), else empty.
  Eigen::MatrixXd y;       ///< samples × q (output feedback), else empty.
  Eigen::MatrixXd r;       ///< samples × p.
  Eigen::MatrixXd u;       ///< samples × m.
  Eigen::Index count = 0;  ///< Rows filled while recording (the rows' count once done).
};

/// Everything the generator needs: the controller's code model and what surrounds it.
struct ControllerSpec {
  CodeModel model;               ///< Controller::code_model() of the controller flown.
  Eigen::Index n = 0;            ///< Entries of the step's x (the plant's states).
  Eigen::Index m = 0;            ///< Inputs.
  Eigen::Index p = 0;            ///< Commands r.
  Eigen::Index ns = 0;           ///< Sliding variables.
  double period = 0.0;           ///< The control period Ts [s], > 0.
  Eigen::VectorXd u_min, u_max;  ///< m each: what the step clamps u to; ±inf for none.
  Eigen::MatrixXd tracked;       ///< n×p: 1 at the state each command tracks (may be empty).
  Eigen::VectorXd u_initial;     ///< m: the command held before the first sample.
  std::vector<std::string> state_names, input_names, command_names;
  std::string title;                         ///< The configuration's title.
  std::string config_name;                   ///< The configuration file (or "embedded default").
  std::string config_hash;                   ///< Hash of the configuration's text.
  std::string fingerprint;                   ///< design_fingerprint() of the gains.
  std::string version = codegen::version();  ///< smc's version.
  std::string command;                       ///< The smc command line that regenerates the files.
  TestVectors vectors;                       ///< Written to PREFIX_test_vectors.h.
  // Output feedback: the estimator the step runs on the measured outputs before the controller.
  /// Estimator::code_model() of the estimator flown (kind "linear_observer"); its kind empty
  /// under full-state feedback.
  CodeModel estimator;
  Eigen::Index q = 0;                     ///< Measured outputs, the step's y; 0: it takes x.
  std::vector<std::string> output_names;  ///< q names of the measured outputs.
  std::string estimator_description;      ///< Estimator::describe(), for the README.
  /// n: the estimate the estimator is reset to (the loop's operating state); empty for zeros.
  Eigen::VectorXd estimate_start;

  /// True when the step takes the measured outputs y and estimates x (q > 0).
  bool output_feedback() const { return q > 0; }
};

/// One generated file.
struct GeneratedFile {
  std::string name;  ///< "PREFIX.h", "PREFIX.c", "PREFIX_test_vectors.h", "README.md".
  std::string text;
};

/// smc's version, as the generated files' header names it.
const char* version();

/// Why `model` cannot be generated (the first refusal, naming the part), or empty.
std::string refusal(const CodeModel& model);

/// Generates the controller of `spec` in `target`'s prefix and precision. With an estimator
/// (spec.output_feedback()) `PREFIX_step(st, y, r, u)` takes the q measured outputs, runs the
/// estimator on them and the last command returned, then the controller on the estimate.
/// @throws CodegenError (kNotGenerated) naming the part (controller or estimator) that has no
///         generator and why; (kBadOptions) for a prefix that is not a C identifier or sizes
///         that disagree.
std::vector<GeneratedFile> generate(const ControllerSpec& spec, const Target& target);

/// Whether `prefix` is a usable C identifier (letters, digits, '_', not starting with a digit,
/// not a C keyword, at most 31 characters). Returns why not, or empty.
std::string prefix_refusal(const std::string& prefix);

}  // namespace smc::codegen
