#pragma once
/// @file design_config.h
/// Configuration → a finished design: loads the plant, builds the designer, runs the chain.

#include <smc/core/controller.h>
#include <smc/core/design.h>
#include <smc/core/gain_schedule.h>
#include <smc/core/operating_model.h>
#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <smc/plugin_loader.h>
#include <smc/study/evaluate.h>
#include <smc/study/problem.h>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include <smc/compose/config.h>
#include <smc/compose/truth_config.h>

namespace smc::compose {

/// A design as configured and computed.
struct DesignJob {
  std::string config_source;  ///< File name, or "<embedded default>".
  LoadedPlant plant;  ///< The nominal plant ([plant.params]): trimmed, linearized, designed on.
  TruthPlant truth;   ///< The plant flown ([plant.params], then [plant.truth]).
  study::Problem problem;    ///< The configuration as a problem: components and their values.
  double delta = 0.0;        ///< The smoothing's width (δ, φ or ε); 0 for "none".
  Design design;             ///< About the operating point (the plant's, or [plant.trim]'s).
  OperatingModel operating;  ///< That point, the model there, and the trim that found it.
  std::vector<ScheduledDesign> schedule;       ///< [schedule]: the design at every point.
  std::vector<std::string> schedule_warnings;  ///< Where interpolating them is suspect.
  std::string uncertainty_origin;              ///< How ΔA, ΔB were declared, if at all.
  nlohmann::json config;                       ///< The full configuration used, overrides applied.
  /// The same nominal plant, problem, operating model and designed schedule, prepared for the
  /// study API: what a study designs again from, with a few values changed.
  std::shared_ptr<const study::PreparedProblem> prepared;
};

/// What the schedule of `job` is on: its state's name, or "the command of <output>"; "" without
/// a schedule.
std::string schedule_variable(const DesignJob& job);

/// The top-level sections a design configuration may have.
const std::vector<std::string>& design_sections();

/// Validates `config`, loads and configures the plant, and runs the design chain.
/// @throws ConfigError (with location) for bad configuration, PluginError for plugin
///         failures, DesignError/CareError when the design is impossible.
DesignJob run_design(const Config& config, const PluginSearchPath& path);

/// A plant.plugin reference as the loader takes it: a relative path to a library ("./x.so",
/// "build/x.so") resolved against the configuration's folder; a name, an absolute path or a
/// Python plant unchanged.
std::string plugin_reference(const Config& config, const std::string& reference);

/// The [plant] table of `config`, which every command that flies or designs needs.
/// @throws ConfigError "<source>: missing [plant]: ..." when it is absent.
Section plant_section(const Config& config);

/// Loads and configures the nominal plant of [plant] (plugin relative to the file's folder if a
/// path); [plant.trim] and [plant.truth] are allowed and read by the caller
/// (operating_config.h, truth_config.h).
/// @throws ConfigError, PluginError with the location of the offending key.
LoadedPlant load_configured_plant(const Config& config, const Section& plant,
                                  const PluginSearchPath& path);

/// Reads [smoothing] (default kind "unit_vector_delta") as a component choice, checked; its
/// width (δ, φ or ε; 0 for "none") goes to `width` when given.
/// @throws ConfigError for an unknown kind (listing the available ones) or a bad width.
study::Choice read_smoothing(const Section& smoothing, double* width = nullptr);

/// "state" or "error" from [reaching] nonlinear_on (default "error": no offset on a held
/// command; the paper's Eq. 21 is "state").
NonlinearOn nonlinear_on(const Section& reaching);

/// [reaching] discretization: "emulated" (default), "explicit" or "implicit".
/// @throws ConfigError for any other word, with the nearest.
Discretization discretization(const Section& reaching);

/// [surface] domain: false for "continuous" (default), true for "discrete".
/// @throws ConfigError for any other word, with the nearest.
bool surface_domain(const Section& surface);

/// The TOML text of the embedded default: the paper's example 2 on the aircraft plant.
const char* default_design_config();

/// Reads `file` ("" is the embedded default, paper example 2), removes each key of `unsets` as
/// `--unset` does, then applies each `key=value` of `overrides` as `--set` does.
/// @throws ConfigError naming the file, or the override, that is wrong.
Config load_config(const std::string& file, const std::vector<std::string>& overrides,
                   const std::vector<std::string>& unsets = {});

}  // namespace smc::compose
