#pragma once
/// @file plant_check.h
/// The consistency check of a plant plugin, shared by `smc plugins --check PATH` and the test
/// helper plant authors use in their own GoogleTest suites (`smc/testing/plant_test.h`).

#include <smc/core/parameters.h>
#include <smc/core/plant.h>
#include <filesystem>
#include <string>
#include <vector>

namespace smc {

/// One finding of a check.
struct PlantCheckItem {
  enum class Level { kPass, kWarning, kFailure };
  Level level = Level::kPass;
  std::string check;   ///< Short name: "load", "metadata", "linear model", ...
  std::string detail;  ///< What was found and, for a failure, the fix.
};

/// All findings for one plugin or plant.
struct PlantCheckReport {
  std::filesystem::path path;  ///< The library checked (empty for check_plant).
  std::string plant;           ///< The plant's name, when it loaded.
  std::vector<PlantCheckItem> items;
  /// True when no item is a failure (warnings allowed).
  bool passed() const;
};

/// Checks a configured plant: metadata and input limits; the nominal model's sizes and
/// finiteness; the operating point (sizes, finite f, equilibrium: a warning if not);
/// derivatives finite and deterministic near the operating point; the linear model against the
/// central-difference linearization of derivatives (relative 1e-5); actual inputs sized,
/// finite and within the limits. Never throws for a misbehaving plant: each problem is an item.
PlantCheckReport check_plant(const Plant& plant);

/// Loads `library` (checking its ABI record and factory, as the loader does), configures it
/// with `params` (the plant's defaults when empty), then runs check_plant(). A load failure is
/// one failed item naming the PluginError kind and message.
PlantCheckReport check_plugin(const std::filesystem::path& library,
                              const ParameterSet& params = {});

/// check_plugin() in a child process (run_isolated): a library that crashes or hangs while it
/// is loaded or checked is one failed item naming the signal (or the hang), and the caller
/// lives on. Call it while the process has one thread.
PlantCheckReport check_plugin_isolated(const std::filesystem::path& library,
                                       const ParameterSet& params = {});

/// The report as text: one line per item, "PASS", "WARN" or "FAIL", then the detail.
std::string format_report(const PlantCheckReport& report);

}  // namespace smc
