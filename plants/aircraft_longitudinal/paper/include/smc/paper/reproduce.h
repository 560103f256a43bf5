#pragma once
/// @file reproduce.h
/// `smc reproduce`: every example of the paper flown with our design and, where the paper
/// prints complete gains, with those; one row per claim of the paper, claim against measured.

#include <smc/core/simulation.h>
#include <smc/plugin_loader.h>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include <smc/compose/simulate_config.h>
#include <smc/output/progress.h>

namespace smc::paper {

/// One simulated case of the reproduction.
struct ReproductionCase {
  std::string id;           ///< e.g. "ex2_printed".
  std::string description;  ///< One line.
  std::string example;      ///< Embedded example file stem.
  std::vector<std::string> overrides;
  compose::SimulationJob job;
  SimulationResult result;
};

/// One claim of the paper with what we measured.
struct ClaimRow {
  std::string example;   ///< "Ex. 1", ...
  std::string claim;     ///< The paper's words.
  std::string measured;  ///< Our figures, designed and (if any) printed gains.
  bool holds = false;    ///< For our own design.
  std::string note;      ///< Why it differs, where it does.
};

/// The whole reproduction.
struct Reproduction {
  std::vector<ReproductionCase> cases;
  std::vector<ClaimRow> claims;
};

/// Runs every case (from the compiled-in examples) and evaluates every claim; `progress`, when
/// given, hears of each case as it starts.
/// @throws what prepare_simulation throws (never for the shipped examples).
Reproduction reproduce(const PluginSearchPath& path, output::Progress* progress = nullptr);

/// How many cases reproduce() flies.
std::size_t case_count();

/// The claims table as aligned text.
void print_claims(std::ostream& out, const Reproduction& r);

/// The claims table as Markdown (for docs/reproduction.md).
std::string claims_markdown(const Reproduction& r);

/// claims.json: every claim and every case's metrics.
nlohmann::json reproduction_json(const Reproduction& r);

}  // namespace smc::paper
