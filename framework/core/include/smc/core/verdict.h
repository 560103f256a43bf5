#pragma once
/// @file verdict.h
/// The three facts about a run, kept apart: it completed; it settled (a test on the final
/// window of its metrics); it met the user's requirements (bounds on metrics by their
/// summary.json paths). docs/concepts.md, "Verdicts", gives the definitions.

#include <smc/core/metrics.h>
#include <smc/core/simulation.h>
#include <optional>
#include <string>
#include <vector>

namespace smc {

/// Tolerances of the settled test. The window itself is MetricOptions::final_window.
struct SettleOptions {
  /// A tracking error settles when max |e| over the final window is at most
  /// error_band · max(max |r|, max |e|) of its output (the command's size, or the error's
  /// own peak for a regulation about zero); in [0, 1).
  double error_band = 0.02;
  /// When every command is held over the window, each state must be at rest there: its
  /// fastest rate in the window at most rate_band times its fastest rate over the run; in
  /// [0, 1]. 1 turns the rate test off.
  double rate_band = 0.02;
};

/// @throws ParameterError ("settling", "error_band" or "rate_band") when out of range; the
///         detail gives the range and an example.
void validate(const SettleOptions& options);

/// The settled test on one run's metrics.
struct Settling {
  bool settled = false;
  /// Why not, in words with the numbers ("h is 90.8 off its command over the final window (band
  /// 4)"); empty when settled.
  std::string reason;
  /// How far from settled: the largest ratio of a window value to its band (the error's, and
  /// the rates' when every command is held); settled when ≤ 1. Finite: a run that did not
  /// complete has 1e6, as has any excess over a band of zero. The tuner
  /// grades the settled constraint by it.
  double excess = 0.0;
  /// Not settled because a tracked output sits off its held command while every state is at
  /// rest (the rate test passes): a steady offset, which a larger gain does not remove, rather
  /// than an oscillation, a drift or a run too short to settle.
  bool steady_offset = false;
};

/// Settles only a completed run; a run that stopped early is "did not complete".
Settling settling(const SimulationResult& result, const SettleOptions& options);

/// One bound on a metric: `path <= value` or `path >= value`.
struct MetricBound {
  std::string path;  ///< A metric path of metric_paths(), e.g. "max_abs_error.h".
  bool at_most = true;
  double value = 0.0;
  std::string text() const;  ///< "max_abs_error.h <= 50".
};

/// Parses "max_abs_error.h <= 50" (also `>=`; `<` and `>` read as `<=` and `>=`).
/// @throws InvalidArgument naming the text and the expected form.
MetricBound parse_bound(const std::string& text);

/// What the user requires of a run: `[requirements]` (none by default; a `[requirements]`
/// section requires settling unless it says `settled = false`).
struct Requirements {
  bool settled = false;             ///< The run must settle.
  std::vector<MetricBound> bounds;  ///< Every bound must hold.
};

/// The outcome of one requirement.
struct RequirementCheck {
  std::string text;             ///< "settled", or the bound's text.
  std::optional<double> value;  ///< The metric's value (none: never reached, or "settled").
  bool met = false;
};

/// The verdict on a run.
struct Verdict {
  bool completed = false;
  Settling settling;
  std::vector<RequirementCheck> requirements;  ///< Empty when none are given.
  bool requirements_met = true;                ///< Every requirement met (true when none).
  /// Completed, settled and every requirement met.
  bool passed() const { return completed && settling.settled && requirements_met; }
};

/// Judges a run. A bound on a metric that has no value (reaching_time never reached) is
/// missed, as is every bound of a run that did not complete.
/// @throws InvalidArgument for a bound on a path that is not a metric of this run.
Verdict judge(const SimulationResult& result, const SettleOptions& settle,
              const Requirements& requirements);

}  // namespace smc
