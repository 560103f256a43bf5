#include <smc/compose/tune_scenarios.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/metric_paths.h>
#include <smc/study/evaluate.h>

namespace smc::compose {

namespace {

// "reaching.lambda[1]" → {"reaching", "lambda", {1}}; empty group when not of that form.
std::tuple<std::string, std::string, std::vector<std::size_t>> split_key(const std::string& key) {
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos || key.find('.', dot + 1) != std::string::npos) return {};
  std::string name = key.substr(dot + 1);
  std::vector<std::size_t> index;
  while (!name.empty() && name.back() == ']') {
    const std::size_t open = name.rfind('[');
    if (open == std::string::npos) return {};
    index.insert(index.begin(), std::stoul(name.substr(open + 1, name.size() - open - 2)));
    name.erase(open);
  }
  return {key.substr(0, dot), name, index};
}

toml::value<double> number(double v) {
  return toml::value<double>(v);
}

// Every metric of a run with its value, in order: what two routes must agree on.
std::vector<std::optional<double>> metric_list(const Metrics& m) {
  std::vector<std::optional<double>> out;
  visit_metrics(
      m, [&](const std::vector<std::string>&, std::optional<double> v) { out.push_back(v); });
  return out;
}

bool same(const study::Flight& a, const study::Flight& b) {
  return a.failure == b.failure && a.result.outcome == b.result.outcome &&
         a.result.t_end == b.result.t_end &&
         metric_list(a.result.metrics) == metric_list(b.result.metrics);
}

}  // namespace

std::int64_t noise_seed(std::uint64_t seed, std::size_t scenario) {
  // splitmix64 of the pair, kept below 2^53 so that it reads back exactly from TOML.
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(scenario) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<std::int64_t>(z & ((std::uint64_t{1} << 53) - 1));
}

ConfigScenarios::ConfigScenarios(const Config& config, const TuneSetup& setup,
                                 const PluginSearchPath& path)
    : base_(config), path_(path) {
  for (const study::TuneVariable& v : setup.spec.variables) keys_.push_back(v.key);
  // The spectral chatter metric (an FFT per input and flight) only when something reads it.
  for (const study::ObjectiveTerm& t : setup.spec.objective) {
    spectral_ = spectral_ || t.metric.find("high_frequency_fraction") != std::string::npos;
  }
  for (const MetricBound& b : setup.spec.constraints) {
    spectral_ = spectral_ || b.path.find("high_frequency_fraction") != std::string::npos;
  }
  for (std::size_t k = 0; k < setup.scenarios.size(); ++k) {
    const TuneScenario& s = setup.scenarios[k];
    Scenario scenario{s.name, config, {}};
    const std::string where = s.where + " ('" + s.name + "')";
    for (const auto& [key, value] : s.set) {
      scenario.config.set(std::string(key.str()), value, where + " set");
    }
    // Noise differs between scenarios and follows the tuning's seed, unless a scenario sets
    // its own: the seed is derived from [tune] seed and the scenario's index.
    if (toml::at_path(scenario.config.root(), "simulation.noise").is_table() &&
        !s.set.contains("simulation.noise.seed")) {
      scenario.config.set("simulation.noise.seed",
                          toml::value<std::int64_t>(noise_seed(setup.spec.optimizer.seed, k)),
                          where + " (derived from tune.seed)");
    }
    try {
      scenario.job = prepare_simulation(scenario.config, path);
    } catch (const ConfigError& e) {
      throw ConfigError(where + ": " + e.what());
    }
    scenarios_.push_back(std::move(scenario));
  }
  // Each variable alone at its start, on every scenario: the key must be a number the
  // configuration accepts.
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    const study::TuneVariable& var = setup.spec.variables[i];
    const std::string where =
        "tune.variables[" + std::to_string(i) + "] (key = \"" + var.key + "\")";
    for (const Scenario& s : scenarios_) {
      const toml::node* existing = toml::at_path(s.config.root(), var.key).node();
      if (existing != nullptr && !existing->is_number()) {
        throw ConfigError(where + ": the configuration gives " + var.key + " as " +
                          (existing->is_array()
                               ? "an array; tune one element, e.g. " + var.key + "[0]"
                           : existing->is_table() ? std::string("a table, not a number")
                                                  : std::string("a string, not a number")));
      }
      Config c = s.config;
      try {
        c.set(var.key, number(var.initial()), where);
        (void)prepare_simulation(c, path);
      } catch (const Error& e) {
        throw ConfigError(where + (scenarios_.size() > 1 ? " in scenario '" + s.name + "'" : "") +
                          ": " + e.what());
      }
    }
  }
  // The direct route when every key is a component parameter of a designed controller.
  direct_ = true;
  for (const std::string& key : keys_) {
    auto [group, parameter, index] = split_key(key);
    const bool component = group == "surface" || group == "reaching" || group == "smoothing";
    const bool reserved = parameter == "designer" || parameter == "law" ||
                          parameter == "nonlinear_on" || parameter == "kind";
    direct_ = direct_ && component && !reserved;
    parsed_.push_back({group, parameter, index});
  }
  for (const Scenario& s : scenarios_) direct_ = direct_ && s.job.design.has_value();
  if (direct_) {
    // Both routes at the start must agree to the last bit, or the configuration route is used.
    std::vector<double> start;
    for (const study::TuneVariable& v : setup.spec.variables) start.push_back(v.initial());
    direct_ = same(fly_direct(scenarios_.front(), start), fly_config(scenarios_.front(), start));
  }
}

Config ConfigScenarios::config_at(std::size_t k, const std::vector<double>& values) const {
  Config c = scenarios_.at(k).config;
  for (std::size_t i = 0; i < keys_.size(); ++i) c.set(keys_[i], number(values[i]), "smc tune");
  return c;
}

SimulationJob ConfigScenarios::job_at(std::size_t k, const std::vector<double>& values) const {
  return prepare_simulation(config_at(k, values), path_);
}

Config ConfigScenarios::tuned(const std::vector<double>& values) const {
  Config c = base_;
  for (std::size_t i = 0; i < keys_.size(); ++i) c.set(keys_[i], number(values[i]), "smc tune");
  // The first scenario's noise, so that the base flies as that scenario (when it overrides
  // nothing else).
  if (const toml::node* seed =
          toml::at_path(scenarios_.front().config.root(), "simulation.noise.seed").node()) {
    c.set("simulation.noise.seed", *seed, "smc tune");
  }
  return c;
}

study::Flight ConfigScenarios::fly(std::size_t k, const std::vector<double>& values) const {
  return direct_ ? fly_direct(scenarios_.at(k), values) : fly_config(scenarios_.at(k), values);
}

study::Flight ConfigScenarios::fly_direct(const Scenario& s,
                                          const std::vector<double>& values) const {
  study::Flight f;
  try {
    const DesignJob& d = *s.job.design;
    study::Problem p = d.problem;
    for (std::size_t i = 0; i < parsed_.size(); ++i) {
      const Key& key = parsed_[i];
      ParameterSet& set = key.group == "surface"    ? p.designer.parameters
                          : key.group == "reaching" ? p.law.parameters
                                                    : p.smoothing.parameters;
      if (key.index.empty()) {
        set.set(key.parameter, values[i]);
        continue;
      }
      ParameterValue v = set.at(key.parameter);
      if (auto* vec = std::get_if<Eigen::VectorXd>(&v); vec && key.index.size() == 1) {
        (*vec)(static_cast<Eigen::Index>(key.index[0])) = values[i];
      } else if (auto* mat = std::get_if<Eigen::MatrixXd>(&v); mat && key.index.size() == 2) {
        (*mat)(static_cast<Eigen::Index>(key.index[0]), static_cast<Eigen::Index>(key.index[1])) =
            values[i];
      } else if (mat && key.index.size() == 1 && mat->cols() == 1) {
        (*mat)(static_cast<Eigen::Index>(key.index[0]), 0) = values[i];
      } else {
        return fly_config(s, values);  // A shape this route does not know.
      }
      set.set(key.parameter, std::move(v));
    }
    const Design design = study::design_problem(p, d.design.model);
    const std::unique_ptr<Controller> controller = study::make_controller(p, design);
    SimulationOptions options = s.job.options;
    options.log_trajectory = false;
    MetricOptions metrics = s.job.metrics;
    metrics.spectral = spectral_;
    f.result = simulate(*s.job.plant.plant, *controller, s.job.references, options, metrics);
    f.settling = settling(f.result, s.job.settle);
  } catch (const std::exception& e) {
    f.failure = e.what();
  }
  return f;
}

study::Flight fly_configuration(Config config,
                                const std::vector<std::pair<std::string, double>>& settings,
                                const PluginSearchPath& path, bool spectral) {
  study::Flight f;
  try {
    for (const auto& [key, value] : settings) config.set(key, number(value), "smc tune");
    SimulationJob job = prepare_simulation(config, path);
    job.options.log_trajectory = false;
    job.metrics.spectral = spectral;
    f.result = run_simulation(job);
    f.settling = settling(f.result, job.settle);
  } catch (const std::exception& e) {
    f.failure = e.what();
  }
  return f;
}

study::Flight ConfigScenarios::fly_config(const Scenario& s,
                                          const std::vector<double>& values) const {
  std::vector<std::pair<std::string, double>> settings;
  for (std::size_t i = 0; i < keys_.size(); ++i) settings.emplace_back(keys_[i], values[i]);
  return fly_configuration(s.config, settings, path_, spectral_);
}

}  // namespace smc::compose
