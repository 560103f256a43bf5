#include <smc/study/montecarlo.h>

#include <smc/base/bytes.h>
#include <smc/base/error.h>
#include <smc/core/metric_paths.h>
#include <algorithm>

namespace smc::study {

namespace {}  // namespace

std::vector<std::string> requirement_names(const Requirements& requirements) {
  std::vector<std::string> names;
  if (requirements.settled) names.emplace_back("settled");
  for (const MetricBound& b : requirements.bounds) names.push_back(b.text());
  return names;
}

SampleRecord fly_sample(const MonteCarloSpec& spec, std::size_t index) {
  SampleRecord s;
  s.index = index;
  if (spec.flights->noisy()) s.noise_seed = noise_seed(spec.seed, index);
  spec.sampler->draw(index, s.values);
  const Flight f = spec.flights->fly(s.values, s.noise_seed);
  const std::size_t requirements =
      (spec.requirements.settled ? 1 : 0) + spec.requirements.bounds.size();
  s.design = f.design;
  s.design_kind = spec.design;
  if (!f.failure.empty()) {
    s.outcome = "failed";
    s.met.assign(requirements, false);
    s.metrics.assign(spec.metrics.size(), std::nullopt);
    return s;
  }
  s.outcome = std::string(to_string(f.result.outcome));
  // Settled by the flight's own test (a sampled settling key changes it), each bound as the
  // requirements give it.
  const Verdict v = judge(f.result, spec.settle, spec.requirements);
  s.settled = f.settling.settled;
  bool met_all = true;
  for (const RequirementCheck& c : v.requirements) {
    s.met.push_back(c.text == "settled" ? s.settled : c.met);
    met_all = met_all && s.met.back();
  }
  s.met.resize(requirements, false);
  s.passed = f.result.completed() && s.settled && met_all;
  if (f.result.completed()) {
    s.metrics = metric_values(f.result.metrics, spec.metrics);
  } else {
    s.metrics.assign(spec.metrics.size(), std::nullopt);
  }
  return s;
}

std::string encode_sample(const SampleRecord& s) {
  ByteWriter out;
  out.put_size(s.index);
  out.put_bool(s.noise_seed.has_value());
  if (s.noise_seed) out.put_size(static_cast<std::uint64_t>(*s.noise_seed));
  out.put_doubles(s.values);
  out.put_string(s.design);
  out.put_bool(s.design_kind == StudyDesign::kRedesigned);
  out.put_string(s.outcome);
  out.put_bool(s.settled);
  out.put_size(s.met.size());
  for (bool m : s.met) out.put_bool(m);
  out.put_bool(s.passed);
  out.put_size(s.metrics.size());
  for (const std::optional<double>& m : s.metrics) out.put_optional(m);
  return out.take();
}

SampleRecord decode_sample(const std::string& bytes) {
  ByteReader in(bytes);
  SampleRecord s;
  s.index = in.get_size();
  if (in.get_bool()) s.noise_seed = static_cast<std::int64_t>(in.get_size());
  s.values = in.get_doubles();
  s.design = in.get_string();
  s.design_kind = in.get_bool() ? StudyDesign::kRedesigned : StudyDesign::kNominal;
  s.outcome = in.get_string();
  s.settled = in.get_bool();
  const std::uint64_t met = in.get_count(1);
  for (std::uint64_t j = 0; j < met; ++j) s.met.push_back(in.get_bool());
  s.passed = in.get_bool();
  const std::uint64_t metrics = in.get_count(1);
  for (std::uint64_t j = 0; j < metrics; ++j) s.metrics.push_back(in.get_optional());
  in.expect_done();
  return s;
}

Runner::Task sample_task(const MonteCarloSpec& spec) {
  return [&spec](std::size_t index, const std::string&) {
    return encode_sample(fly_sample(spec, index));
  };
}

bool run_samples(const MonteCarloSpec& spec, std::vector<SampleRecord>& records,
                 const SampleBatch& on_batch, const std::atomic<bool>* stop, const Runner* runner) {
  const std::size_t total = spec.sampler->size();
  const ThreadRunner local(spec.threads);
  const Runner& on = runner != nullptr ? *runner : local;
  const std::size_t batch = std::max<std::size_t>(64, 32 * on.concurrency());
  std::size_t first = records.size();
  const auto flush = [&] {
    if (on_batch) on_batch(records, first);
    first = records.size();
  };
  const bool complete = on.map(
      records.size(), total, sample_task(spec), {},
      [&](std::size_t index, std::string&& bytes) {
        records.push_back(decode_sample(bytes));
        if (records.size() - first == batch || index + 1 == total) flush();
      },
      stop);
  flush();  // Progress at the end, also when nothing was left to fly.
  return complete;
}

}  // namespace smc::study
