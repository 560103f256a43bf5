#pragma once
/// @file montecarlo_config.h
/// [montecarlo] of a configuration: distributions over numeric keys, how they are sampled, and
/// what the report looks at.
///
///     [montecarlo]
///     samples = 2000
///     seed = 1
///     sampling = "latin_hypercube"          # or "random" (the default)
///     [[montecarlo.parameters]]
///     keys = ["plant.params.d_Mq", "plant.params.d_MdE"]   # each drawn on its own
///     distribution = "uniform"
///     min = -0.2
///     max = 0.2

#include <smc/study/sampling.h>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <smc/compose/config.h>

#include <smc/compose/truth_config.h>

namespace smc::compose {

/// One sampled key.
struct UncertainKey {
  std::string key;    ///< Dotted, e.g. "plant.params.d_Mq" or "reaching.lambda[0]".
  std::string where;  ///< "montecarlo.parameters[2]", for messages.
  study::Distribution distribution;
};

/// [montecarlo] as read.
struct MonteCarloSetup {
  std::vector<UncertainKey> parameters;
  /// The plan of the parameters' distributions (parameters, correlation, sampling, seed,
  /// samples).
  study::SamplingPlan plan;
  std::vector<std::string> metrics;  ///< Reported metrics (default: compare's columns).
  std::string rank_by;               ///< The metric whose largest values are the worst samples.
  std::size_t worst = 10;            ///< How many worst samples the report lists.
  /// [montecarlo] redesign: kNominal (the default) samples plant.params.* as plant.truth.*,
  /// so that every sample flies the nominal design.
  StudyDesign design = StudyDesign::kNominal;
};

/// The largest sample count of one run (10^9).
inline constexpr std::size_t kMaxSamples = 1000000000;

/// Reads [montecarlo] of `config`; `samples` and `seed`, when given (the command line), replace
/// its own. Metric paths are read as given (checked by check_montecarlo_metrics()).
/// @throws ConfigError located at the offending key: no [montecarlo], no parameter, a key given
///         twice, an unknown distribution or field, bounds in the wrong order, a negative
///         standard deviation, a correlation that does not fit or is not a correlation, a
///         sample count of zero or above kMaxSamples.
MonteCarloSetup read_montecarlo(const Config& config, std::optional<std::size_t> samples,
                                std::optional<std::uint64_t> seed);

}  // namespace smc::compose
