#pragma once
/// @file codegen_job.h
/// A configured job's controller through `smc codegen`: the generator's spec (with test vectors
/// flown from the job), the generated controller flown in place of the library's, and the
/// back-to-back flight that compares them sample by sample.

#include <smc/codegen/generate.h>
#include <smc/codegen/sil.h>
#include <smc/core/simulation.h>
#include <smc/core/verdict.h>
#include <cstddef>
#include <filesystem>
#include <string>

#include <smc/compose/simulate_config.h>

namespace smc::compose {

/// How codegen_spec() makes the spec.
struct CodegenOptions {
  /// Samples of the library controller on the job's own flight written as test vectors.
  std::size_t vectors = 256;
  /// The step clamps its command to the plant's input limits (PlantInfo); without, it returns
  /// the command as the library computes it (for a plant whose limits act inside its actuator
  /// model, not on the command).
  bool clamp = true;
  /// The vectors' commands for a single-precision step: the library fed x and r rounded to
  /// float, as the step receives them.
  bool single = false;
};

/// The spec of the controller `job` flies, with test vectors from the job's flight.
/// `config_name` names the configuration in the files. An output-feedback job ([measurement]
/// and [estimator]) adds its estimator's code model, the measured outputs' count and names, and
/// the controller bound to the sensors (integral action reads a measured output); its vectors
/// hold the readings y the controller was told of, and the flight holds the command at the
/// input limits, as the generated step keeps it.
/// @throws CodegenError (kNotGenerated) for a controller or an estimator that refuses, naming
///         the part and why, or for a computation delay; (kBadOptions) when the estimator's
///         sensors disagree with the measurement.
codegen::ControllerSpec codegen_spec(const SimulationJob& job, const std::string& config_name,
                                     const CodegenOptions& options = {});

/// The folder compiled and checked against `job`: the same sizes, the same measured outputs
/// for a folder of output feedback, and the same gains (the fingerprint of codegen.json against
/// the job's).
/// @throws CodegenError (kBadDirectory) for a folder of another job, or as compile() does.
std::shared_ptr<const codegen::CompiledCode> compile_for(const SimulationJob& job,
                                                         const std::filesystem::path& folder);

/// `job` with its controller replaced by the compiled one (a fresh instance per run).
/// @throws as compile_for().
void fly_generated(SimulationJob& job, const std::filesystem::path& folder);

/// What flying the generated controller back to back with the library's found.
struct BackToBackRun {
  codegen::BackToBackReport report;  ///< In the loop: the generated step; beside it, the library's.
  SimulationResult generated;        ///< The flight on the generated commands.
  Verdict generated_verdict;
  SimulationResult library;  ///< The job flown by the library alone, clamped as the step.
  Verdict library_verdict;
  /// The job as configured (the library's command unclamped), when the step clamps: whether
  /// clamping the command at the input limits changes the verdict of the design itself.
  Verdict unclamped_verdict;
  bool clamps = false;  ///< The step clamps at some finite limit.
  /// The generated flight's verdict equals the library's, clamped as the step.
  bool same_verdict() const;
  /// Clamping changed the verdict: the unclamped library flight's differs from the clamped one.
  bool clamp_changes_verdict() const;
};

/// Flies the job on the generated step of `folder` with the library controller computing every
/// sample beside it, and flies it again on the library alone for its verdict.
/// @throws as compile_for().
BackToBackRun back_to_back(const SimulationJob& job, const std::filesystem::path& folder);

}  // namespace smc::compose
