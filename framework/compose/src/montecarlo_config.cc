#include <smc/compose/montecarlo_config.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <algorithm>
#include <cmath>

namespace smc::compose {

namespace {

using study::DistributionKind;

DistributionKind kind_of(const Section& s) {
  const std::string name = s.string("distribution");
  const std::vector<std::string> names = {"uniform", "normal", "truncated_normal", "log_uniform"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (name == names[i]) return static_cast<DistributionKind>(i);
  }
  throw s.error("distribution", no_such_name("distribution", name, names));
}

study::Distribution read_distribution(const Section& s) {
  study::Distribution d;
  d.kind = kind_of(s);
  std::vector<std::string> fields;
  switch (d.kind) {
    case DistributionKind::kUniform:
    case DistributionKind::kLogUniform:
      fields = {"min", "max"};
      break;
    case DistributionKind::kNormal:
      fields = {"mean", "std"};
      break;
    case DistributionKind::kTruncatedNormal:
      fields = {"mean", "std", "min", "max"};
      break;
  }
  std::vector<std::string> allowed = {"key", "keys", "distribution"};
  allowed.insert(allowed.end(), fields.begin(), fields.end());
  s.allow_only(allowed);
  for (const std::string& f : fields) {
    const double v = s.number(f);
    if (f == "min") d.min = v;
    if (f == "max") d.max = v;
    if (f == "mean") d.mean = v;
    if (f == "std") d.std = v;
  }
  try {
    study::validate(d);
  } catch (const InvalidArgument& e) {
    throw s.error(e.what());
  }
  return d;
}

// [[montecarlo.parameters]]: each a distribution of one key, or of several drawn each on its
// own; no key sampled twice.
void read_sampled_keys(const Section& mc, MonteCarloSetup& out) {
  for (const Section& p : mc.tables("parameters")) {
    const study::Distribution d = read_distribution(p);
    if (p.has("key") == p.has("keys")) {
      throw p.error(
          "give the sampled key as key = \"plant.params.x\", or several drawn each on "
          "its own as keys = [...]");
    }
    for (const std::string& given :
         p.has("key") ? std::vector<std::string>{p.string("key")} : p.strings("keys")) {
      const std::string key = study_key(given, out.design);
      for (const UncertainKey& k : out.parameters) {
        if (k.key == key) {
          throw p.error(p.has("key") ? "key" : "keys",
                        "'" + key + "' is sampled twice (also by " + k.where + ")");
        }
      }
      out.parameters.push_back({key, p.name(), d});
    }
  }
  if (out.parameters.empty()) {
    throw mc.error("parameters",
                   "give at least one: [[montecarlo.parameters]] key = \"plant.params.dB_LO\", "
                   "distribution = \"uniform\", min = -0.3, max = 0");
  }
  for (const UncertainKey& k : out.parameters) out.plan.parameters.push_back(k.distribution);
}

// The plan's sample count, seed (each from the command line when given), sampling and
// correlation, checked together.
void read_plan(const Section& mc, std::optional<std::size_t> samples,
               std::optional<std::uint64_t> seed, MonteCarloSetup& out) {
  const double count = samples ? static_cast<double>(*samples) : mc.number_or("samples", 1000.0);
  if (!(count >= 1.0) || count != std::floor(count) || count > static_cast<double>(kMaxSamples)) {
    const std::string text = format_number(count, 6);
    const std::string why = "the sample count must be a whole number from 1 to 10^9, got " + text;
    if (samples) throw ConfigError("--samples: " + why);
    throw mc.error("samples", why);
  }
  out.plan.samples = static_cast<std::size_t>(count);
  const double s = seed ? static_cast<double>(*seed) : mc.number_or("seed", 1.0);
  if (!seed && (!(s >= 0.0) || s != std::floor(s) || s > 9007199254740992.0)) {
    throw mc.error("seed", "must be a whole number from 0 to 2^53");
  }
  out.plan.seed = seed ? *seed : static_cast<std::uint64_t>(s);
  const std::string sampling = mc.string_or("sampling", "random");
  if (sampling != "random" && sampling != "latin_hypercube") {
    throw mc.error(
        "sampling",
        "must be \"random\" (independent draws) or \"latin_hypercube\", got '" + sampling + "'");
  }
  out.plan.latin_hypercube = sampling == "latin_hypercube";
  if (mc.has("correlation")) {
    out.plan.correlation = mc.matrix("correlation");
    const auto d = static_cast<Eigen::Index>(out.parameters.size());
    if (out.plan.correlation.rows() != d || out.plan.correlation.cols() != d) {
      throw mc.error("correlation", "must be " + std::to_string(d) + "x" + std::to_string(d) +
                                        ", one row and column per sampled key in order (" +
                                        std::to_string(out.plan.correlation.rows()) + "x" +
                                        std::to_string(out.plan.correlation.cols()) + " given)");
    }
  }
  try {
    study::validate(out.plan);
  } catch (const InvalidArgument& e) {
    throw mc.error(e.what());
  }
}

}  // namespace

MonteCarloSetup read_montecarlo(const Config& config, std::optional<std::size_t> samples,
                                std::optional<std::uint64_t> seed) {
  const Section mc = config.top().table("montecarlo");
  if (!mc.present()) {
    throw ConfigError(config.source() +
                      ": no [montecarlo] section: add [[montecarlo.parameters]] with key, "
                      "distribution and its bounds (see docs/montecarlo.md)");
  }
  mc.allow_only({"samples", "seed", "sampling", "correlation", "parameters", "metrics", "rank_by",
                 "worst", "redesign"});
  MonteCarloSetup out;
  out.design = mc.flag_or("redesign", false) ? StudyDesign::kRedesigned : StudyDesign::kNominal;
  read_sampled_keys(mc, out);
  read_plan(mc, samples, seed, out);
  if (mc.has("metrics")) out.metrics = mc.strings("metrics");
  if (mc.has("rank_by")) out.rank_by = mc.string("rank_by");
  const double worst = mc.number_or("worst", 10.0);
  if (!(worst >= 0.0) || worst != std::floor(worst) || worst > 1000.0) {
    throw mc.error("worst", "must be a whole number from 0 to 1000");
  }
  out.worst = static_cast<std::size_t>(worst);
  return out;
}

}  // namespace smc::compose
