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
#include <smc/compose/gnuplot.h>
#include <smc/compose/montecarlo_config.h>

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

/// What the samples say. Every figure carries the sample count it rests on.
struct MonteCarloReport {
  std::size_t samples = 0;  ///< Flown.
  std::size_t planned = 0;
  /// One verdict's share of the flown samples. Verdicts that coincide by definition are one
  /// row: a run settles only once it has completed, so the requirement "settled" is the
  /// stable row; with no bound required, "passed" is the stable row too.
  struct Fraction {
    std::string what;  ///< "completed", "stable (completed and settled)", a bound's text, "passed".
    /// The other verdicts this row is by definition ("settled (required)", "passed (every
    /// requirement)"); empty when none.
    std::vector<std::string> same_as;
    std::size_t count = 0;
    std::size_t n = 0;  ///< The samples it rests on (every flown sample).
    double fraction = 0.0;
    study::Interval ci;  ///< 95% Wilson interval.
  };
  std::vector<Fraction> fractions;
  /// The rank correlation of each key with a metric is significant when its two-sided p-value
  /// times the number of sampled keys (Bonferroni) is below this.
  static constexpr double kAlpha = 0.05;
  struct Quantiles {
    std::string metric;
    std::size_t defined = 0;     ///< Completed samples where it has a finite value: the n.
    std::vector<double> values;  ///< At report_quantiles(); empty when defined == 0.
    /// The key with the smallest p-value, when it is significant at kAlpha after the
    /// Bonferroni correction over the keys; empty when no key is (or none is defined).
    std::string driver;
    std::optional<study::RankCorrelation> driver_test;  ///< The driver's correlation.
    /// Some key has a defined correlation with the metric (so an empty driver means "no key
    /// is significant", not "undefined").
    bool tested = false;
  };
  std::vector<Quantiles> quantiles;
  /// Spearman rank correlation of each key (rows) with each metric (columns), over the
  /// completed samples where the metric is defined, with its p-value and 95% interval; empty
  /// (undefined) with fewer than 3 such samples or when the key or the metric is constant.
  std::vector<std::vector<std::optional<study::RankCorrelation>>> correlation;
  std::vector<std::size_t> worst;  ///< Indices into the records, worst first.
  std::size_t failed = 0;          ///< Samples that could not be flown (outcome "failed").
  /// Why the first failed sample failed (flown again for its message); empty when none did.
  std::string first_failure;
};

/// The quantile levels of the report: 0, 5, 25, 50, 75, 95 and 100%.
const std::vector<double>& report_quantiles();

/// The statistics of `records`.
MonteCarloReport montecarlo_report(const MonteCarloJob& job,
                                   const std::vector<SampleRecord>& records);
/// report.md.
std::string montecarlo_markdown(const MonteCarloJob& job, const std::vector<SampleRecord>& records,
                                const MonteCarloReport& report);
/// montecarlo.json: the plan, the fractions, quantiles, correlations and worst samples.
nlohmann::json montecarlo_json(const MonteCarloJob& job, const std::vector<SampleRecord>& records,
                               const MonteCarloReport& report);

/// The figures of the samples: the gnuplot scripts of histograms.png (a panel per metric,
/// each with its n, its axis the metric with its unit from the plant, metric_label()) and,
/// for a significant driver, scatter.png, with the data files they read written into `dir`,
/// and a note for each figure left out. Titles are wrapped to the figure's width
/// (gnuplot_title()).
/// @throws Error when a data file cannot be written.
FigureSet montecarlo_figure_scripts(const std::filesystem::path& dir, const MonteCarloJob& job,
                                    const std::vector<SampleRecord>& records,
                                    const MonteCarloReport& report);

/// histograms.png (a panel per metric, each with its n) and scatter.png (the ranking metric
/// against its driver, drawn only when a key is significant) in `dir`.
/// @returns notes on figures not drawn.
std::vector<std::string> write_montecarlo_figures(const std::filesystem::path& dir,
                                                  const MonteCarloJob& job,
                                                  const std::vector<SampleRecord>& records,
                                                  const MonteCarloReport& report);

/// The whole command on a folder: checks it (absent or empty, or `force`; with `resume` it
/// must hold this run's run.json and samples.csv), streams samples.csv, then writes report.md,
/// montecarlo.json, histograms.png and (for a significant driver) scatter.png atomically.
/// @returns the records (all when not stopped) and notes on figures not drawn.
/// @throws Error for a folder that cannot be used, naming it and the fix.
std::vector<SampleRecord> run_montecarlo(
    const MonteCarloJob& job, const std::filesystem::path& dir, bool force, bool resume,
    std::vector<std::string>& notes,
    const std::function<void(std::size_t, std::size_t)>& progress = {},
    const std::atomic<bool>* stop = nullptr, const Runner* runner = nullptr);

}  // namespace smc::compose
