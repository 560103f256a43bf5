#pragma once
/// @file compare_config.h
/// [compare] of a configuration: the axes of a comparison grid, each a list of named variants
/// that override the base configuration by dotted key, and how the grid is ranked.
///
///     [compare]
///     rank_by = "chatter.inputs.dE_cmd.total_variation_rate"
///     [[compare.surface]]
///     name = "lqr"
///     [[compare.surface]]
///     name = "place"
///     set = { "surface.designer" = "pole_placement", "surface.poles" = [-1.3, -2.6] }
///     unset = ["surface.Q"]
///     [[compare.scenario]]
///     name = "dB25"
///     set = { "plant.params.dB_LO" = -0.25 }
///
/// The axis named "scenario" holds the scenarios every variant is flown on; every other axis
/// (in the order of the file) is a design axis, and a variant of the grid is one choice on each.

#include <smc/core/metrics.h>
#include <smc/core/plant.h>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <smc/compose/config.h>

#include <smc/compose/truth_config.h>

namespace smc::compose {

/// One choice on an axis: keys removed, then keys set, on the base configuration.
struct CompareChoice {
  std::string name;
  std::string where;  ///< "compare.reaching[2]", for messages.
  /// The dotted keys set, and their values (`values[i]` for `keys[i]`): a nested table in
  /// `set` is walked down, so `set = { reaching = { k1 = 2 } }` sets reaching.k1 and keeps
  /// the rest of [reaching].
  std::vector<std::string> keys;
  toml::array values;
  std::vector<std::string> unset;  ///< Keys removed before anything is set (when present).
  bool tuned = false;              ///< Variants with this choice are tuned first ([tune]).
  /// A scenario's `redesign` (or [compare] redesign): kNominal sets its plant.params.* keys as
  /// plant.truth.*, so that every variant flies its nominal design on the scenario's truth.
  StudyDesign design = StudyDesign::kNominal;
};

/// One axis of the grid.
struct CompareAxis {
  std::string name;
  std::vector<CompareChoice> choices;
};

/// [compare] as read.
struct CompareSetup {
  std::vector<CompareAxis> axes;  ///< Design axes, in the order of the file.
  /// The scenario axis: one "nominal" without overrides when the grid has none.
  std::vector<CompareChoice> scenarios;
  std::string rank_by;               ///< The metric path variants are ranked by (lower is better).
  std::vector<std::string> metrics;  ///< The metric columns of the table.
};

/// The default columns: the response (every tracked output's IAE, then its max_abs_final,
/// overshoot and settling_time), the chatter (every input's total_variation_rate, then its
/// high_frequency_fraction, both over the sliding phase), reaching_time, and every input's
/// saturation_fraction and rms effort. The first is the default ranking.
std::vector<std::string> default_compare_metrics(const PlantInfo& info,
                                                 const std::vector<std::string>& tracked);

/// Reads [compare] of `config`. Metric paths are read as given (empty when not given):
/// check_compare_metrics() checks them once a cell has been prepared.
/// @throws ConfigError located at the offending key: no [compare] or no design axis, an
///         empty axis, a duplicate or unusable variant name, a `set` that is not a table, an
///         `unset` key that neither the configuration nor any variant has, an unknown key of
///         a variant.
CompareSetup read_compare(const Config& config);

/// Fills in the default columns (default_compare_metrics()) and ranking metric (the first
/// column) where none were given, and checks every path against `layout`, the metrics of the
/// study's runs (metric_layout()); `rank_by` joins the columns when it is not one. [compare]
/// and [montecarlo] share it.
/// @throws ConfigError at `section`.rank_by or .metrics for an unknown path, with the nearest.
void check_metric_columns(const Section& section, std::vector<std::string>& metrics,
                          std::string& rank_by, const Metrics& layout, const PlantInfo& info,
                          const std::vector<std::string>& tracked);

/// The configuration of one cell: `base` with, for the design choice `choice` (an index per
/// axis) and then scenario `scenario` (none: the variant alone), every `unset` key removed (when
/// present) and then every key set, in axis order. The same configuration `smc simulate` reads with
/// the same
/// `--unset` and `--set` (load_config() removes before it sets).
/// @throws ConfigError naming the variant for a key that cannot be set (a path through a
///         value that is not a table, an element past the end of an array).
Config cell_config(const Config& base, const CompareSetup& setup,
                   const std::vector<std::size_t>& choice, std::optional<std::size_t> scenario);

}  // namespace smc::compose
