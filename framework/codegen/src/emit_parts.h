#pragma once
// The generators of each part: smoothings, reaching laws, controllers. Internal to smc_codegen.

#include <smc/codegen/generate.h>
#include <smc/core/code_model.h>
#include <string>

#include "c_writer.h"

namespace smc::codegen::detail {

/// The static functions PREFIX_sign(v) and PREFIX_unit_gain(norm) of the smoothing that the
/// laws use (w.uses_sign, w.uses_unit_gain), as the library's Smoothing computes them.
/// @throws CodegenError (kNotGenerated) for a smoothing the generator does not know.
std::string emit_smoothing(const CodeModel& smoothing, CWriter& w);

/// A reaching law's statements inside a controller function: `psi` computes psi[0..m) from
/// s[0..m); `advance` advances the law's state in `st` after the sample. `id` prefixes its
/// tables and state members.
struct LawCode {
  std::string psi;
  std::string advance;
};

/// @throws CodegenError (kNotGenerated) for a law that refuses or that the generator does not
///         know.
LawCode emit_law(const CodeModel& law, Eigen::Index m, const std::string& id, CWriter& w);

/// The sizes a controller function works on.
struct Sizes {
  Eigen::Index n = 0, m = 0, p = 0, ns = 0;
  double period = 0.0;
  Eigen::MatrixXd E;  ///< n×p: the state each command tracks (empty when unknown).
  /// Output feedback: the C expression of the sensors' last reading (q entries, a member of the
  /// state `st`), for integral action on a measured output; empty under full-state feedback.
  std::string reading;
  Eigen::Index q = 0;
};

/// What the step needs of the generated estimator.
struct ObserverCode {
  std::string function;  ///< PREFIX_<id>(st, y, u, x_hat).
  std::string fresh;     ///< C condition on `st`: this sample reads y (a sensor sample).
  std::string reading;   ///< C expression of the last reading kept in `st` (q entries).
};

/// Emits `static void PREFIX_<id>(PREFIX_state* st, const PREFIX_real* y, const PREFIX_real* u,
/// PREFIX_real* x_hat)` for the estimator `model` (kind "linear_observer"), as the library's
/// LinearObserver computes it: the prediction on the last command u (skipped at the first
/// sample), the correction on y at sensor samples, x_hat = x~ + x_op; its memory (x~, the first
/// flag, the last reading, a sensor counter when the sensor period is longer than the control
/// period) into the state, started at x~ = `start` - x_op.
/// @throws CodegenError (kNotGenerated) for an estimator that refuses or is unknown;
///         (kBadOptions) when its tables disagree with n, m, q.
ObserverCode emit_observer(const CodeModel& model, Eigen::Index n, Eigen::Index m, Eigen::Index q,
                           const Eigen::VectorXd& start, const std::string& id, CWriter& w);

/// Emits `static void PREFIX_<id>(PREFIX_state* st, const PREFIX_real* x, const PREFIX_real* r,
/// PREFIX_real* u, PREFIX_real* s)` for the controller `model` (and the functions of its
/// parts first; their tables and state members are named after `id`): u unclamped, s the sliding
/// variable, st advanced. Returns the function's name.
/// @throws CodegenError (kNotGenerated) for a part that refuses or is unknown.
std::string emit_controller(const CodeModel& model, const Sizes& sizes, const std::string& name,
                            CWriter& w);

/// The C loop statements of y[i] = Σ_j A[i][j] v[j] (+ more terms), summed in order from zero
/// as the library's products are. `A` is a row-major table of `cols` columns.
std::string product(const std::string& y, const std::string& A, Eigen::Index rows,
                    Eigen::Index cols, const std::string& v, int depth);

}  // namespace smc::codegen::detail
