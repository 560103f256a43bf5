#pragma once
/// @file sil.h
/// Software in the loop: a folder written by `smc codegen` compiled with the host's C compiler,
/// loaded, and flown as a Controller in place of the library's; and the back-to-back check that
/// flies the generated step while the library controller computes the same samples beside it.

#include <smc/codegen/generate.h>
#include <smc/core/controller.h>
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>

namespace smc::codegen {

/// A folder's manifest (codegen.json).
struct GeneratedFolder {
  std::filesystem::path dir;
  std::string prefix;
  Real real = Real::kDouble;
  Eigen::Index n = 0, m = 0, p = 0, ns = 0;
  Eigen::VectorXd u_min, u_max;  ///< What the step clamps to (±inf for none).
  /// Output feedback: the q measured outputs the step takes instead of the states ("measured"
  /// in codegen.json); 0 when it takes x (a full-state folder, or one without the key).
  Eigen::Index q = 0;
  std::string fingerprint;  ///< The gains' fingerprint when it was generated.
  std::string config_hash;
};

/// Reads DIR/codegen.json and checks that DIR/PREFIX.c and PREFIX.h are there.
/// @throws CodegenError (kBadDirectory) naming what is missing or malformed.
GeneratedFolder read_folder(const std::filesystem::path& dir);

/// The generated code compiled into a shared object and loaded (one per folder; shared by the
/// controllers made from it).
class CompiledCode;

/// Compiles the folder's C with the host's compiler ($CC, else cc; C99, -O2,
/// -ffp-contract=off) beside a small adapter that converts double to PREFIX_real, and loads it.
/// Waits at most 120 s.
/// @throws CodegenError (kNoCompiler) when there is no C compiler, (kCompileFailed) with the
///         compiler's words, (kBadDirectory) when the library's sizes disagree with the manifest.
std::shared_ptr<const CompiledCode> compile(const GeneratedFolder& folder);

/// The manifest of the folder `code` was compiled from.
const GeneratedFolder& folder_of(const CompiledCode& code);

/// A fresh controller that flies the compiled step (its own state; reset() is PREFIX_init()).
/// Its sizes are the manifest's; x and r go to PREFIX_real, u comes back to double. A folder of
/// output feedback (q > 0) estimates the state itself: its step takes the last reading given to
/// sensed() instead of the x̂ passed to sample(); bind_sensors() throws CodegenError
/// (kBadDirectory) unless the loop measures q outputs (and a full-state folder ignores it).
std::unique_ptr<Controller> make_generated_controller(std::shared_ptr<const CompiledCode> code);

/// What a back-to-back flight found: the generated commands against the library's (clamped to
/// the input limits) at every sample, both fed the same x and r.
struct BackToBackReport {
  long long samples = 0;
  Eigen::VectorXd max_abs;  ///< Per input: max |u_generated − u_library|.
  Eigen::VectorXd peak;     ///< Per input: max |u_library|.
  long long faults = 0;     ///< Samples where the generated step held its command.
  /// Samples where the two sliding variables have opposite signs in some channel (the state
  /// within rounding of a switching surface): left out of max_abs, since a discontinuous term
  /// (sgn, v/|v| at 0) then differs by its jump in any precision. 0 in double.
  long long sides_differ = 0;
  /// Per input: max_abs / peak (max_abs itself where the peak is 0).
  Eigen::VectorXd relative() const;
  /// The largest of relative().
  double worst_relative() const;
};

/// Flies `generated` in the loop, and at every sample evaluates `library` on the same x and r
/// too (with `single`, x and r rounded to float, as the single-precision step receives them),
/// recording into `report` (kept by the caller; reset() clears it). u_min and u_max are the
/// limits the generated step clamps to (±inf for none).
std::unique_ptr<Controller> make_back_to_back(std::unique_ptr<Controller> generated,
                                              std::unique_ptr<Controller> library,
                                              Eigen::VectorXd u_min, Eigen::VectorXd u_max,
                                              std::shared_ptr<BackToBackReport> report,
                                              bool single = false);

}  // namespace smc::codegen
