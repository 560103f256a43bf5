#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <smc/core/metric_paths.h>

namespace smc {

void visit_metrics(
    const Metrics& m,
    const std::function<void(const std::vector<std::string>&, std::optional<double>)>& visit) {
  visit({"duration"}, m.duration);
  for (const ErrorMetrics& e : m.tracking) visit({"max_abs_error", e.name}, e.max_abs);
  const auto errors = [&](const char* group, const ErrorMetrics& e) {
    visit({group, e.name, "max_abs"}, e.max_abs);
    visit({group, e.name, "iae"}, e.iae);
    visit({group, e.name, "ise"}, e.ise);
    visit({group, e.name, "max_abs_final"}, e.max_abs_final);
    visit({group, e.name, "final"}, e.final);
  };
  for (const ErrorMetrics& e : m.tracking) {
    errors("tracking", e);
    visit({"tracking", e.name, "command_max_abs"}, e.command_max_abs);
    visit({"tracking", e.name, "command_range_final"}, e.command_range_final);
    visit({"tracking", e.name, "overshoot"}, e.overshoot);
    visit({"tracking", e.name, "settling_time"}, e.settling_time);
  }
  for (const ErrorMetrics& e : m.states) {
    errors("state_deviation", e);
    visit({"state_deviation", e.name, "max_rate"}, e.max_rate);
    visit({"state_deviation", e.name, "max_rate_final"}, e.max_rate_final);
  }
  visit({"final_window_start"}, m.final_window_start);
  visit({"reaching_time"}, m.reaching_time);
  visit({"reaching_epsilon"}, m.reaching_epsilon);
  for (const InputMetrics& in : m.inputs) {
    visit({"saturation_fraction", in.name}, in.saturation_fraction);
  }
  for (const InputMetrics& in : m.inputs) {
    visit({"effort", in.name, "l1"}, in.effort_l1);
    visit({"effort", in.name, "rms"}, in.effort_rms);
  }
  visit({"chatter", "cutoff_hz"}, m.chatter_cutoff_hz);
  visit({"chatter", "window_start"}, m.chatter_window_start);
  visit({"chatter", "switch_band"}, m.switch_band);
  for (const InputMetrics& in : m.inputs) {
    visit({"chatter", "inputs", in.name, "total_variation_rate"}, in.total_variation_rate);
    visit({"chatter", "inputs", in.name, "high_frequency_fraction"}, in.high_frequency_fraction);
    visit({"chatter", "inputs", in.name, "total_variation_rate_run"}, in.total_variation_rate_run);
    visit({"chatter", "inputs", in.name, "high_frequency_fraction_run"},
          in.high_frequency_fraction_run);
  }
  for (const SlidingMetrics& s : m.sliding) {
    visit({"chatter", "sliding", s.name, "sign_switch_rate"}, s.sign_switch_rate);
    visit({"chatter", "sliding", s.name, "sign_switch_rate_run"}, s.sign_switch_rate_run);
    visit({"chatter", "sliding", s.name, "max_abs"}, s.max_abs);
  }
  for (const EstimationMetrics& e : m.estimation) {
    visit({"estimation", e.name, "rms"}, e.rms);
    visit({"estimation", e.name, "max_abs"}, e.max_abs);
    visit({"estimation", e.name, "rms_final"}, e.rms_final);
    visit({"estimation", e.name, "max_abs_final"}, e.max_abs_final);
  }
}

std::vector<std::string> metric_paths(const Metrics& m) {
  std::vector<std::string> paths;
  visit_metrics(m, [&](const std::vector<std::string>& path, std::optional<double>) {
    paths.push_back(join(path, "."));
  });
  return paths;
}

namespace {

// A path as the metrics name it: without the optional "metrics." of a configuration key.
std::string metric_key(const std::string& path) {
  return path.rfind("metrics.", 0) == 0 ? path.substr(8) : path;
}

[[noreturn]] void throw_no_metric(const Metrics& m, const std::string& path) {
  const std::vector<std::string> paths = metric_paths(m);
  // The groups, each once, rather than every path of every state.
  std::vector<std::string> groups;
  for (const std::string& p : paths) {
    const std::string group = p.substr(0, p.find('.'));
    if (groups.empty() || groups.back() != group) groups.push_back(group);
  }
  throw InvalidArgument("no metric '" + path + "'" + did_you_mean(metric_key(path), paths) +
                        "; this run has " + std::to_string(paths.size()) +
                        " metric paths in the groups " + join(groups) +
                        " (docs/concepts.md, \"Metrics\"; `smc simulate --json` shows them)");
}

}  // namespace

std::vector<std::optional<double>> metric_values(const Metrics& m,
                                                 const std::vector<std::string>& paths) {
  std::vector<std::string> keys;
  for (const std::string& path : paths) keys.push_back(metric_key(path));
  std::vector<std::optional<double>> values(paths.size());
  std::vector<bool> found(paths.size(), false);
  std::size_t left = paths.size();
  visit_metrics(m, [&](const std::vector<std::string>& p, std::optional<double> v) {
    if (left == 0) return;
    const std::string joined = join(p, ".");
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (!found[i] && keys[i] == joined) {
        found[i] = true;
        values[i] = v;
        --left;
      }
    }
  });
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (!found[i]) throw_no_metric(m, paths[i]);
  }
  return values;
}

std::optional<double> metric_value(const Metrics& m, const std::string& path) {
  return metric_values(m, {path}).front();
}

Metrics metric_layout(const std::vector<std::string>& states,
                      const std::vector<std::string>& inputs, Eigen::Index sliding,
                      const std::vector<std::string>& tracked, bool estimated) {
  Metrics m;
  const auto named = [](const std::string& name) {
    ErrorMetrics e;
    e.name = name;
    return e;
  };
  for (const std::string& name : tracked) m.tracking.push_back(named(name));
  for (const std::string& name : states) m.states.push_back(named(name));
  for (const std::string& name : inputs) {
    InputMetrics in;
    in.name = name;
    in.high_frequency_fraction_run = 0.0;  // The layout has every path, this one included.
    m.inputs.push_back(std::move(in));
  }
  for (Eigen::Index i = 0; i < sliding; ++i) m.sliding.push_back({"s" + std::to_string(i + 1)});
  if (estimated) {
    for (const std::string& name : states) m.estimation.push_back({name, "", 0, 0, 0, 0});
    for (const std::string& name : inputs)
      m.estimation.push_back({"fault_" + name, "", 0, 0, 0, 0});
  }
  return m;
}

}  // namespace smc
