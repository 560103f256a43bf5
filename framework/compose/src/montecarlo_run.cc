#include <smc/compose/montecarlo_run.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/hash.h>
#include <smc/core/metric_paths.h>
#include <algorithm>
#include <charconv>
#include <fstream>

#include <smc/compose/compare_config.h>
#include <smc/compose/tune_scenarios.h>
#include <smc/output/json_values.h>
#include <smc/output/plot_data.h>

namespace smc::compose {

namespace {

namespace fs = std::filesystem;

double parse_double(const std::string& text, const std::string& where) {
  double v = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) {
    throw Error(where + ": '" + text + "' is not a number");
  }
  return v;
}

bool parse_flag(const std::string& text, const std::string& where) {
  if (text != "0" && text != "1") throw Error(where + ": '" + text + "' is not 0 or 1");
  return text == "1";
}

SampleRecord parse_line(const MonteCarloJob& job, const std::string& line,
                        const std::string& where) {
  const std::vector<std::string> f = output::csv_fields(line);
  const std::size_t d = job.setup.parameters.size(), r = job.requirements.size(),
                    m = job.setup.metrics.size();
  const std::size_t noise = job.flights->noisy() ? 1 : 0;
  if (f.size() != 1 + noise + d + 2 + 2 + r + 1 + m) {
    throw Error(where + ": " + std::to_string(f.size()) + " fields, the header has " +
                std::to_string(1 + noise + d + 2 + 2 + r + 1 + m));
  }
  SampleRecord s;
  s.index = static_cast<std::size_t>(parse_double(f[0], where));
  std::size_t k = 1;
  if (noise) {
    std::int64_t seed = 0;
    const std::string& text = f[k++];
    const auto r = std::from_chars(text.data(), text.data() + text.size(), seed);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size()) {
      throw Error(where + ": '" + text + "' is not a noise seed");
    }
    s.noise_seed = seed;
  }
  for (std::size_t j = 0; j < d; ++j) s.values.push_back(parse_double(f[k++], where));
  if (f[k] != row_word(job.setup.design)) {
    throw Error(where + ": design '" + f[k] + "' is not this run's '" + row_word(job.setup.design) +
                "'");
  }
  ++k;
  s.design_kind = job.setup.design;
  s.design = f[k++];
  s.outcome = f[k++];
  s.settled = parse_flag(f[k++], where);
  for (std::size_t j = 0; j < r; ++j) s.met.push_back(parse_flag(f[k++], where));
  s.passed = parse_flag(f[k++], where);
  for (std::size_t j = 0; j < m; ++j, ++k) {
    s.metrics.push_back(f[k].empty() ? std::nullopt
                                     : std::optional<double>(parse_double(f[k], where)));
  }
  return s;
}

}  // namespace

MonteCarloJob prepare_montecarlo(const Config& config, const PluginSearchPath& path,
                                 std::optional<std::size_t> samples,
                                 std::optional<std::uint64_t> seed, std::size_t threads) {
  MonteCarloJob job;
  job.config_source = config.source();
  job.config = std::make_shared<const Config>(config);
  job.path = path;
  job.threads = threads;
  job.setup = read_montecarlo(config, samples, seed);
  job.sampler = std::make_shared<const study::Sampler>(job.setup.plan);
  std::vector<std::string> keys;
  for (const UncertainKey& k : job.setup.parameters) {
    check_numeric_key(config, k.key, k.where + " (key = \"" + k.key + "\")");
    keys.push_back(k.key);
  }
  check_nominal_study(config, keys, job.setup.design, "montecarlo");
  std::vector<double> first;
  job.sampler->draw(0, first);
  const SimulationJob base = prepare_simulation(config, path);
  job.title = base.title;
  std::vector<std::string> tracked;
  for (const TrackedReference& r : base.references) {
    tracked.push_back(base.plant.info.state_names.at(static_cast<std::size_t>(r.state)));
  }
  const PlantInfo& info = base.plant.info;
  const Metrics layout = metric_layout(info.state_names, info.input_names,
                                       static_cast<Eigen::Index>(info.input_names.size()), tracked);
  check_metric_columns(config.top().table("montecarlo"), job.setup.metrics, job.setup.rank_by,
                       layout, info, tracked);
  // The chatter FFT only when a reported metric or a requirement reads it.
  bool spectral = false;
  for (const std::string& m : job.setup.metrics) {
    spectral = spectral || m.find("high_frequency_fraction") != std::string::npos;
  }
  for (const MetricBound& b : base.requirements.bounds) {
    spectral = spectral || b.path.find("high_frequency_fraction") != std::string::npos;
  }
  if (base.requirements.settled) job.requirements.push_back("settled");
  for (const MetricBound& b : base.requirements.bounds) job.requirements.push_back(b.text());
  auto flights = std::make_shared<ConfigFlights>(config, keys, first, path, spectral);
  // A key that cannot be set (an element past the end) or that nothing reads stops the run
  // here; a value that a plant or component refuses is a sample's result, wherever it falls.
  const Config first_config = flights->config_at(first);
  try {
    (void)prepare_simulation(first_config, path);
  } catch (const UnknownKeyError& e) {
    throw UnknownKeyError("montecarlo: sample 0: " + std::string(e.what()));
  } catch (const Error&) {
  }
  job.flights = std::move(flights);
  return job;
}

SampleRecord fly_sample(const MonteCarloJob& job, std::size_t index) {
  SampleRecord s;
  s.index = index;
  if (job.flights->noisy()) s.noise_seed = noise_seed(job.setup.plan.seed, index);
  job.sampler->draw(index, s.values);
  const study::Flight f = job.flights->fly(s.values, s.noise_seed);
  const SimulationJob& base = job.flights->job();
  s.design = f.design;
  s.design_kind = job.setup.design;
  if (!f.failure.empty()) {
    s.outcome = "failed";
    s.met.assign(job.requirements.size(), false);
    s.metrics.assign(job.setup.metrics.size(), std::nullopt);
    return s;
  }
  s.outcome = output::outcome_name(f.result.outcome);
  // Settled by the flight's own test (a sampled settling key changes it), each bound as
  // [requirements] gives it (no numeric key of it can be sampled).
  const Verdict v = smc::judge(f.result, base.settle, base.requirements);
  s.settled = f.settling.settled;
  bool met_all = true;
  for (const RequirementCheck& c : v.requirements) {
    s.met.push_back(c.text == "settled" ? s.settled : c.met);
    met_all = met_all && s.met.back();
  }
  s.met.resize(job.requirements.size(), false);
  s.passed = f.result.completed() && s.settled && met_all;
  for (const std::string& m : job.setup.metrics) {
    s.metrics.push_back(f.result.completed() ? metric_value(f.result.metrics, m) : std::nullopt);
  }
  return s;
}

std::string samples_header(const MonteCarloJob& job) {
  std::string out = "index";
  if (job.flights->noisy()) out += ",simulation.noise.seed";
  for (const UncertainKey& k : job.setup.parameters) out += "," + output::csv_field(k.key);
  out += ",design,design_fingerprint,outcome,settled";
  for (const std::string& r : job.requirements) out += "," + output::csv_field("met: " + r);
  out += ",passed";
  for (const std::string& m : job.setup.metrics) out += "," + output::csv_field(m);
  return out + "\n";
}

std::string sample_line(const SampleRecord& s) {
  std::string out = std::to_string(s.index);
  if (s.noise_seed) out += "," + std::to_string(*s.noise_seed);
  for (double v : s.values) {
    out += ",";
    append_round_trip(out, v);
  }
  out +=
      "," + row_word(s.design_kind) + "," + s.design + "," + s.outcome + (s.settled ? ",1" : ",0");
  for (bool m : s.met) out += m ? ",1" : ",0";
  out += s.passed ? ",1" : ",0";
  for (const std::optional<double>& m : s.metrics) {
    out += ",";
    if (m) append_round_trip(out, *m);
  }
  return out + "\n";
}

std::vector<SampleRecord> read_samples(const MonteCarloJob& job, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error("cannot read '" + file.string() + "' to resume");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = samples_header(job);
  if (text.compare(0, header.size(), header) != 0) {
    throw Error("'" + file.string() +
                "' is not this run's: its header differs (other keys, metrics or requirements); "
                "start a new run in another folder");
  }
  std::vector<SampleRecord> out;
  std::vector<double> drawn;
  for (std::size_t at = header.size(); at < text.size();) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) break;  // A line torn by the interruption.
    const std::string where = file.filename().string() + " line " + std::to_string(out.size() + 2);
    SampleRecord s = parse_line(job, text.substr(at, end - at), where);
    job.sampler->draw(out.size(), drawn);
    if (s.index != out.size() || s.values != drawn) {
      throw Error(where + ": sample " + std::to_string(s.index) + " is not this plan's sample " +
                  std::to_string(out.size()) + "; start a new run in another folder");
    }
    out.push_back(std::move(s));
    at = end + 1;
  }
  return out;
}

Runner::Task sample_task(const MonteCarloJob& job) {
  return
      [&job](std::size_t index, const std::string&) { return sample_line(fly_sample(job, index)); };
}

std::vector<fs::path> plugin_files(const MonteCarloJob& job) {
  return {job.flights->job().plant.path};
}

bool run_samples(const MonteCarloJob& job, std::vector<SampleRecord>& records, const fs::path& csv,
                 const std::function<void(std::size_t, std::size_t)>& progress,
                 const std::atomic<bool>* stop, const Runner* runner) {
  const std::size_t total = job.sampler->size();
  const ThreadRunner local(job.threads);
  const Runner& on = runner != nullptr ? *runner : local;
  const std::size_t batch = std::max<std::size_t>(64, 32 * on.concurrency());
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv, std::ios::binary | std::ios::app);
    if (!out) throw Error("cannot append to '" + csv.string() + "'");
  }
  // Whole lines only, a batch at a time: an interrupted run leaves a file to resume.
  std::string pending;
  std::size_t lines = 0;
  const auto flush = [&] {
    if (out.is_open() && !pending.empty()) {
      out << pending;
      out.flush();
      if (!out) throw Error("cannot append to '" + csv.string() + "' (disk full?)");
    }
    pending.clear();
    lines = 0;
    if (progress) progress(records.size(), total);
  };
  const bool complete = on.map(
      records.size(), total, sample_task(job), {},
      [&](std::size_t index, std::string&& line) {
        // Kept as the file has it, so that a resumed run computes from the same numbers.
        records.push_back(parse_line(job, line.substr(0, line.size() - 1), "sample"));
        pending += line;
        if (++lines == batch || index + 1 == total) flush();
      },
      stop);
  flush();
  return complete;
}

}  // namespace smc::compose
