#pragma once
/// @file montecarlo.h
/// A Monte Carlo study: samples drawn from a plan, each flown (Flights), judged and recorded,
/// in parallel on a Runner and appended in sample order. The records are the same to the last
/// bit for a seed, whatever the runner, its thread or rank count, and however often the run
/// was interrupted and resumed: a sample's values and noise come from (seed, index) alone.

#include <smc/base/runner.h>
#include <smc/core/verdict.h>
#include <smc/study/flights.h>
#include <smc/study/sampling.h>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace smc::study {

/// What a Monte Carlo run samples, flies and records.
struct MonteCarloSpec {
  std::shared_ptr<const Sampler> sampler;  ///< Its plan's parameters are flights->keys().
  std::shared_ptr<const Flights> flights;
  /// Seeds each sample's measurement noise (noise_seed(seed, index)) when flights->noisy().
  std::uint64_t seed = 0;
  std::vector<std::string> metrics;  ///< The metric paths recorded per sample.
  std::string rank_by;        ///< The metric whose largest values are the worst (in metrics).
  std::size_t worst = 10;     ///< How many worst samples the statistics list.
  SettleOptions settle;       ///< A sample's settled test is its flight's own.
  Requirements requirements;  ///< What a sample must meet to pass.
  StudyDesign design = StudyDesign::kNominal;  ///< Recorded with every sample.
  std::size_t threads = 0;                     ///< Of the default runner; 0: the machine's.
};

/// The names of `requirements` in the order of SampleRecord::met: "settled" when required,
/// then each bound's text.
std::vector<std::string> requirement_names(const Requirements& requirements);

/// One flown sample.
struct SampleRecord {
  std::size_t index = 0;
  /// The measurement noise's seed, noise_seed(seed, index), when the flights are noisy.
  std::optional<std::int64_t> noise_seed;
  std::vector<double> values;  ///< Per sampled key.
  /// The fingerprint of the design the sample flew; empty when it failed before it had one.
  std::string design;
  StudyDesign design_kind = StudyDesign::kNominal;  ///< The run's.
  std::string outcome;  ///< "completed", "diverged", "plant_error" or "failed".
  bool settled = false;
  std::vector<bool> met;                       ///< Per requirement_names().
  bool passed = false;                         ///< Completed, settled and every requirement.
  std::vector<std::optional<double>> metrics;  ///< Per spec.metrics (empty: undefined).
};

/// Flies sample `index`. @throws InvalidArgument when index >= spec.sampler->size().
SampleRecord fly_sample(const MonteCarloSpec& spec, std::size_t index);

/// The task of a Runner that flies sample `index` (the input is unused) and returns its
/// record encoded (encode_sample()). The spec must outlive it.
Runner::Task sample_task(const MonteCarloSpec& spec);

/// A record as bytes, every double by its bits, and back.
/// @throws Error (decode) for bytes that are not a record.
std::string encode_sample(const SampleRecord& record);
SampleRecord decode_sample(const std::string& bytes);

/// Called after each batch of samples appended: the records, and the index of the first one
/// appended since the last call. Where a caller writes them out and reports progress.
using SampleBatch =
    std::function<void(const std::vector<SampleRecord>& records, std::size_t first)>;

/// Flies samples records.size() … sampler->size() − 1 on `runner` (default: spec.threads
/// threads of this process) and appends them to `records` in sample order, `on_batch` called
/// after every batch of at least 64 (and after the last). A set `stop` ends the run after the
/// samples in flight.
/// @returns true when every sample is done.
bool run_samples(const MonteCarloSpec& spec, std::vector<SampleRecord>& records,
                 const SampleBatch& on_batch = {}, const std::atomic<bool>* stop = nullptr,
                 const Runner* runner = nullptr);

}  // namespace smc::study
