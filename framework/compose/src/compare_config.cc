#include <smc/compose/compare_config.h>

#include <optional>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/metric_paths.h>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace smc::compose {

namespace {

constexpr const char* kScenarioAxis = "scenario";

// The leaves of `table` under `prefix`, in the table's order: nested tables are walked down.
void leaves(const toml::table& table, const std::string& prefix, CompareChoice& out) {
  for (const auto& [k, v] : table) {
    const std::string key = prefix + std::string(k.str());
    if (const toml::table* t = v.as_table(); t != nullptr && !t->empty()) {
      leaves(*t, key + ".", out);
      continue;
    }
    out.keys.push_back(key);
    out.values.push_back(v);
  }
}

CompareChoice read_choice(const Section& s, const std::vector<std::string>& taken,
                          std::optional<bool> redesign) {
  std::vector<std::string> allowed = {"name", "set", "unset", "tuned"};
  if (redesign) allowed.push_back("redesign");  // A scenario's.
  s.allow_only(allowed);
  CompareChoice out;
  out.where = s.name();
  out.name = s.folder_name("name", taken);
  if (redesign) {
    out.design =
        s.flag_or("redesign", *redesign) ? StudyDesign::kRedesigned : StudyDesign::kNominal;
  }
  if (s.has("set")) {
    const toml::table* set = s.node("set").as_table();
    if (set == nullptr) {
      throw s.error("set", "must be a table of overrides: set = { \"reaching.rho\" = 5.0 }");
    }
    leaves(*set, "", out);
  }
  if (redesign) {
    // A scenario's plant parameter perturbs the truth only, unless it redesigns.
    for (std::string& key : out.keys) key = study_key(key, out.design);
    for (std::size_t i = 0; i < out.keys.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (out.keys[i] == out.keys[j]) {
          throw s.error("set", "sets " + out.keys[i] + " twice (as plant.params and plant.truth)");
        }
      }
    }
  }
  if (s.has("unset")) out.unset = s.strings("unset");
  out.tuned = s.flag_or("tuned", false);
  return out;
}

bool has_key(const toml::table& root, const std::string& key) {
  return toml::at_path(root, key).node() != nullptr;
}

// Sets a choice's keys on `config`; a failure names the choice.
void apply_sets(Config& config, const CompareChoice& c) {
  for (std::size_t i = 0; i < c.keys.size(); ++i) {
    config.set(c.keys[i], *c.values.get(i), c.where + " ('" + c.name + "') set");
  }
}

}  // namespace

std::vector<std::string> default_compare_metrics(const PlantInfo& info,
                                                 const std::vector<std::string>& tracked) {
  // The response first: what a step leaves constant (max_abs_error, its initial error) is not
  // among them.
  std::vector<std::string> out;
  for (const char* metric : {"iae", "max_abs_final", "overshoot", "settling_time"}) {
    for (const std::string& y : tracked) out.push_back("tracking." + y + "." + metric);
  }
  for (const std::string& u : info.input_names) {
    out.push_back("chatter.inputs." + u + ".total_variation_rate");
  }
  for (const std::string& u : info.input_names) {
    out.push_back("chatter.inputs." + u + ".high_frequency_fraction");
  }
  out.push_back("reaching_time");
  for (const std::string& u : info.input_names) out.push_back("saturation_fraction." + u);
  for (const std::string& u : info.input_names) out.push_back("effort." + u + ".rms");
  return out;
}

namespace {

// The axes of [compare], in the order of the file (a TOML table does not keep it).
std::vector<std::string> axis_keys(const Section& compare) {
  std::vector<std::pair<int, std::string>> axes;
  for (const std::string& key : compare.keys()) {
    if (key == "rank_by" || key == "metrics" || key == "redesign") continue;
    const toml::node& n = compare.node(key);
    if (!n.is_array_of_tables() && !(n.is_array() && n.as_array()->empty())) {
      throw compare.error(key,
                          "is not a setting of [compare] (rank_by, metrics, redesign) nor an axis: "
                          "write "
                          "an axis as [[compare." +
                              key + "]] blocks with name and set");
    }
    axes.emplace_back(n.source().begin.line, key);
  }
  std::sort(axes.begin(), axes.end());
  std::vector<std::string> keys;
  for (const auto& [line, key] : axes) keys.push_back(key);
  return keys;
}

// The axis `key` of [compare] into `out` (its scenarios, or a design axis); every key one of
// its choices sets is added to `unsettable`.
void read_axis(const Section& compare, const std::string& key, bool redesign,
               std::vector<std::string>& unsettable, CompareSetup& out) {
  CompareAxis axis{key, {}};
  std::vector<std::string> names;
  for (const Section& s : compare.tables(key)) {
    axis.choices.push_back(
        read_choice(s, names, key == kScenarioAxis ? std::optional<bool>(redesign) : std::nullopt));
    names.push_back(axis.choices.back().name);
    for (const std::string& k : axis.choices.back().keys) unsettable.push_back(k);
  }
  if (axis.choices.empty()) {
    throw compare.error(key, "is an empty axis: give it at least one variant, or remove it");
  }
  if (key != kScenarioAxis) {
    out.axes.push_back(std::move(axis));
    return;
  }
  for (const CompareChoice& c : axis.choices) {
    if (c.tuned) {
      throw ConfigError(c.where +
                        ": a scenario cannot be tuned; mark a design variant "
                        "tuned = true instead");
    }
  }
  out.scenarios = std::move(axis.choices);
}

// An unset key must exist somewhere, or it is a typo.
void check_unsets(const Config& config, const CompareSetup& setup,
                  const std::vector<std::string>& unsettable) {
  const auto check = [&](const CompareChoice& c) {
    for (const std::string& key : c.unset) {
      if (!has_key(config.root(), key) &&
          std::find(unsettable.begin(), unsettable.end(), key) == unsettable.end()) {
        throw UnknownKeyError(c.where + " ('" + c.name +
                              "') unset: the configuration has no key '" + key +
                              "' and no variant sets it");
      }
    }
  };
  for (const CompareAxis& axis : setup.axes) {
    for (const CompareChoice& c : axis.choices) check(c);
  }
  for (const CompareChoice& c : setup.scenarios) check(c);
}

}  // namespace

CompareSetup read_compare(const Config& config) {
  const Section compare = config.top().table("compare");
  if (!compare.present()) {
    throw ConfigError(config.source() +
                      ": no [compare] section: add axes of variants, e.g. [[compare.reaching]] "
                      "blocks with name and set (see docs/compare.md)");
  }
  CompareSetup out;
  if (compare.has("rank_by")) out.rank_by = compare.string("rank_by");
  if (compare.has("metrics")) out.metrics = compare.strings("metrics");
  const bool redesign = compare.flag_or("redesign", false);
  std::vector<std::string> unsettable;  // Every key some choice sets.
  for (const std::string& key : axis_keys(compare))
    read_axis(compare, key, redesign, unsettable, out);
  if (out.axes.empty()) {
    throw compare.error(
        "give at least one design axis, e.g. [[compare.reaching]] blocks with "
        "name and set; [[compare.scenario]] alone compares nothing");
  }
  if (out.scenarios.empty()) {
    out.scenarios.push_back({"nominal",
                             "compare",
                             {},
                             {},
                             {},
                             false,
                             redesign ? StudyDesign::kRedesigned : StudyDesign::kNominal});
  }
  check_unsets(config, out, unsettable);
  return out;
}

void check_metric_columns(const Section& section, std::vector<std::string>& metrics,
                          std::string& rank_by, const Metrics& layout, const PlantInfo& info,
                          const std::vector<std::string>& tracked) {
  if (metrics.empty()) metrics = default_compare_metrics(info, tracked);
  if (rank_by.empty()) rank_by = metrics.front();
  for (const std::string& path : metrics) {
    try {
      (void)metric_value(layout, path);
    } catch (const InvalidArgument& e) {
      throw section.error("metrics", e.what());
    }
  }
  try {
    (void)metric_value(layout, rank_by);
  } catch (const InvalidArgument& e) {
    throw section.error("rank_by", e.what());
  }
  if (std::find(metrics.begin(), metrics.end(), rank_by) == metrics.end()) {
    metrics.insert(metrics.begin(), rank_by);
  }
}

Config cell_config(const Config& base, const CompareSetup& setup,
                   const std::vector<std::size_t>& choice, std::optional<std::size_t> scenario) {
  Config config = base;
  std::vector<const CompareChoice*> chosen;
  for (std::size_t a = 0; a < setup.axes.size(); ++a) {
    chosen.push_back(&setup.axes[a].choices.at(choice.at(a)));
  }
  if (scenario) chosen.push_back(&setup.scenarios.at(*scenario));
  for (const CompareChoice* c : chosen) {
    for (const std::string& key : c->unset) {
      if (has_key(config.root(), key)) config.remove_key(key);
    }
  }
  for (const CompareChoice* c : chosen) apply_sets(config, *c);
  return config;
}

}  // namespace smc::compose
