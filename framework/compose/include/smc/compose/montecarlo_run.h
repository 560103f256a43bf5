#pragma once
/// @file montecarlo_run.h
/// `smc montecarlo` as a library call: a configuration with [montecarlo] → its samples flown,
/// streamed to samples.csv in sample order, and the statistics of them. The result is the same
/// to the last bit for a seed, whatever the thread count and however often the run was
/// interrupted and resumed: every sample's values and noise come from (seed, index) alone,
/// and the report is computed from the samples as samples.csv holds them.

#include <smc/base/runner.h>
#include <smc/study/sampling.h>
#include <smc/study/statistics.h>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <smc/compose/config.h>
#include <smc/compose/config_flights.h>
#include <smc/compose/montecarlo_config.h>
#include <smc/output/gnuplot.h>

namespace smc::compose {

/// A Monte Carlo run as configured: the configuration prepared once, the sampler built.
struct MonteCarloJob {
  std::string config_source;
  std::string title;
  std::shared_ptr<const Config> config;
  PluginSearchPath path;
  MonteCarloSetup setup;
  std::shared_ptr<const ConfigFlights> flights;
  std::shared_ptr<const study::Sampler> sampler;
  std::vector<std::string> requirements;  ///< "settled" (when required) and each bound's text.
  std::size_t threads = 0;                ///< 0: the machine's.
};

/// Reads [montecarlo], prepares the configuration and checks every key at the first sample's
/// values and every metric path. `samples` and `seed` replace [montecarlo]'s own.
/// @throws ConfigError (located) for a bad [montecarlo] or a key the configuration does not
///         take as a number (with the nearest), and as prepare_simulation() does.
MonteCarloJob prepare_montecarlo(const Config& config, const PluginSearchPath& path,
                                 std::optional<std::size_t> samples = std::nullopt,
                                 std::optional<std::uint64_t> seed = std::nullopt,
                                 std::size_t threads = 0);

/// One sample as samples.csv holds it.
struct SampleRecord {
  std::size_t index = 0;
  /// The measurement noise's seed, noise_seed(seed, index), when the configuration has
  /// [simulation.noise] (it replaces simulation.noise.seed, so samples see different noise).
  std::optional<std::int64_t> noise_seed;
  std::vector<double> values;  ///< Per sampled key.
  /// The fingerprint of the design the sample flew (design_fingerprint()); empty when it
  /// failed before it had one.
  std::string design;
  StudyDesign design_kind = StudyDesign::kNominal;  ///< The run's [montecarlo] redesign.
  std::string outcome;  ///< "completed", "diverged", "plant_error" or "failed".
  bool settled = false;
  std::vector<bool> met;                       ///< Per job.requirements.
  bool passed = false;                         ///< Completed, settled and every requirement.
  std::vector<std::optional<double>> metrics;  ///< Per setup.metrics (empty: undefined).
};

/// Flies sample `index`.
SampleRecord fly_sample(const MonteCarloJob& job, std::size_t index);

/// The task of a Runner that flies sample `index` (the input is unused) and returns its
/// samples.csv line. The job must outlive it.
Runner::Task sample_task(const MonteCarloJob& job);

/// The plugin libraries the job loads (canonical paths): what every rank must have alike.
std::vector<std::filesystem::path> plugin_files(const MonteCarloJob& job);

/// The header line of samples.csv (with its newline).
std::string samples_header(const MonteCarloJob& job);
/// One line of samples.csv (with its newline); doubles round-trip exactly.
std::string sample_line(const SampleRecord& record);
/// Reads samples.csv back: every complete line whose index follows the previous one, from 0
/// (a torn last line is dropped).
/// @throws Error when the header is not this job's, or a line does not parse.
std::vector<SampleRecord> read_samples(const MonteCarloJob& job, const std::filesystem::path& file);

/// Flies samples `records.size()` … size()−1 in parallel and appends them to `records` in
/// sample order, each appended to `csv` (when not empty) as soon as it and all before it are
/// done. `progress` gets (done, total). A set `stop` ends the run after the samples in flight.
/// The samples fly on `runner` (default: job.threads threads of this process); the records
/// are the same wherever they flew.
/// @returns true when every sample is done.
bool run_samples(const MonteCarloJob& job, std::vector<SampleRecord>& records,
                 const std::filesystem::path& csv = {},
                 const std::function<void(std::size_t, std::size_t)>& progress = {},
                 const std::atomic<bool>* stop = nullptr, const Runner* runner = nullptr);

}  // namespace smc::compose
