#include <smc/report/compare_report.h>

#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <smc/core/metric_paths.h>
#include <sstream>

#include <smc/compose/compare_run.h>
#include <smc/output/json_values.h>
#include <smc/output/markdown.h>
#include <smc/output/plot_data.h>
#include <smc/report/run_report.h>

namespace smc::report {

using namespace smc::compose;
using study::CompareLog;
using study::CompareRank;
using study::CompareResult;
using study::CompareRow;
using study::CompareTuning;
using study::row_metric;
using namespace smc::output;

using detail::markdown_cell;

namespace {

// A short column header for a metric path; the legend under the table gives the paths.
std::string header(const std::string& path) {
  const auto starts = [&](const std::string& p) { return path.rfind(p, 0) == 0; };
  const auto ends = [&](const std::string& s) {
    return path.size() > s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  const auto middle = [&](std::size_t head, std::size_t tail) {
    return path.substr(head, path.size() - head - tail);
  };
  if (starts("max_abs_error.")) return "max abs e " + path.substr(14);
  if (starts("tracking.") && ends(".iae")) return "IAE " + middle(9, 4);
  if (starts("tracking.") && ends(".max_abs_final")) return "final abs e " + middle(9, 14);
  if (starts("tracking.") && ends(".overshoot")) return "overshoot " + middle(9, 10);
  if (starts("tracking.") && ends(".settling_time")) return "t settle " + middle(9, 14);
  if (path == "reaching_time") return "t reach";
  if (starts("chatter.inputs.") && ends(".total_variation_rate")) {
    return "TV " + middle(15, 21);
  }
  if (starts("chatter.inputs.") && ends(".high_frequency_fraction")) {
    return "HF " + middle(15, 24);
  }
  if (starts("saturation_fraction.")) return "sat " + path.substr(20);
  if (starts("effort.") && ends(".rms")) return "rms " + middle(7, 4);
  return path;
}

std::string cell(const std::optional<double>& v) {
  return v ? format_number(*v, 4) : std::string("–");
}

// "ok", "diverged at 3.2 s: ...", or the failure, for a row.
std::string status(const CompareRow& row) {
  if (!row.failure.empty()) return "failed: " + row.failure;
  if (!row.result.completed()) {
    return std::string(to_string(row.result.outcome)) + " at " +
           format_number(row.result.t_end, 4) + " s: " + row.result.message;
  }
  if (!row.verdict->settling.settled) return "not settled: " + row.verdict->settling.reason;
  return "ok";
}

std::optional<double> value(const CompareRow& row, const std::string& path) {
  return row_metric(row, path);
}

// Whether some flown cell requires a bound: otherwise passing is, by definition, being stable
// (completed and settled), and the two are one column.
bool any_bound(const CompareResult& r) {
  for (const CompareRow& row : r.rows) {
    if (!row.verdict) continue;
    for (const RequirementCheck& c : row.verdict->requirements) {
      if (c.text != "settled") return true;
    }
  }
  return false;
}

// The heading: what was flown, and which design each scenario's rows flew.
void compare_intro_markdown(std::ostream& out, const CompareJob& job, const CompareResult& r) {
  out << "# smc compare: " << markdown_cell(job.title.empty() ? job.config_source : job.title)
      << "\n\n"
      << job.variants.size() << " variants × " << job.setup.scenarios.size() << " scenarios ("
      << r.rows.size() << " flights";
  std::size_t tuned = 0;
  for (const CompareVariant& v : job.variants) tuned += v.tuned ? 1 : 0;
  if (tuned > 0) out << ", " << tuned << " variants tuned first";
  const std::size_t scenarios = job.setup.scenarios.size();
  out << ")" << (r.complete ? "" : "; INCOMPLETE: stopped before every cell flew")
      << ". Each cell is one flight (n = 1: one realization of any configured noise, no "
         "spread); each variant's ranking rests on its "
      << plural(static_cast<long long>(scenarios), "scenario") << ".\n\n";
  // Which controller each scenario's rows flew: the nominal design, or one that knew the truth.
  std::vector<std::string> redesigned;
  for (const CompareChoice& c : job.setup.scenarios) {
    if (c.design == StudyDesign::kRedesigned) redesigned.push_back(c.name);
  }
  if (redesigned.empty()) {
    out << "Every variant is " << describe(StudyDesign::kNominal) << " by the scenarios.\n\n";
  } else if (redesigned.size() == job.setup.scenarios.size()) {
    out << "Every variant is " << describe(StudyDesign::kRedesigned) << ", by redesign = true.\n\n";
  } else {
    out << "Each variant is " << describe(StudyDesign::kNominal) << ", except on "
        << join(redesigned, ", ") << " (redesign = true), where it is redesigned on the "
        << "scenario's plant.\n\n";
  }
}

// The table of every flight, one row per variant and scenario, and its legend.
void compare_rows_markdown(std::ostream& out, const CompareJob& job, const CompareResult& r,
                           bool bounded) {
  const std::vector<std::string>& metrics = job.setup.metrics;
  out << "| variant | scenario | " << (bounded ? "stable | passed |" : "stable = passed |");
  for (const std::string& m : metrics) out << " " << markdown_cell(header(m)) << " |";
  out << " status |\n|---|---|---|" << (bounded ? "---|" : "");
  for (std::size_t i = 0; i < metrics.size(); ++i) out << "---|";
  out << "---|\n";
  for (const CompareRow& row : r.rows) {
    out << "| " << markdown_cell(job.variants[row.variant].name) << " | "
        << markdown_cell(job.setup.scenarios[row.scenario].name) << " | "
        << (row.stable() ? "yes" : "no") << " |";
    if (bounded) out << " " << (row.verdict && row.verdict->passed() ? "yes" : "no") << " |";
    for (const std::string& m : metrics) out << " " << cell(value(row, m)) << " |";
    out << " " << markdown_cell(status(row)) << " |\n";
  }
  out << "\nColumns: ";
  std::vector<std::string> legend;
  for (const std::string& m : metrics) legend.push_back(header(m) + " = " + m);
  out << markdown_cell(join(legend, "; ")) << ". stable: completed and settled; "
      << (bounded ? "passed: also every requirement of [requirements]."
                  : "passed is the same by definition, as no cell requires a bound.")
      << " " << cell(std::nullopt) << ": no value.\n\n";
}

// "Ranking by" the ranking metric, and the variants that pass everywhere.
void compare_ranking_markdown(std::ostream& out, const CompareJob& job, const CompareResult& r,
                              bool bounded) {
  const std::size_t scenarios = job.setup.scenarios.size();
  out << "## Ranking by " << markdown_cell(job.setup.rank_by)
      << (scenarios > 1 ? " on the worst of the " + std::to_string(scenarios) + " scenarios"
                        : std::string())
      << " (lower first; the variants that pass everywhere rank first)\n\n"
      << "| rank | variant | " << markdown_cell(header(job.setup.rank_by)) << " | worst scenario | "
      << (bounded ? "stable everywhere | passes everywhere |\n|---|---|---|---|---|---|\n"
                  : "stable = passed everywhere |\n|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < r.ranking.size(); ++i) {
    const CompareRank& k = r.ranking[i];
    out << "| " << (k.worst ? std::to_string(i + 1) : cell(std::nullopt)) << " | "
        << markdown_cell(job.variants[k.variant].name) << " | " << cell(k.worst) << " | "
        << (k.worst ? markdown_cell(job.setup.scenarios[k.worst_scenario].name)
                    : cell(std::nullopt))
        << " | " << (k.stable_everywhere ? "yes" : "no") << " |";
    if (bounded) out << " " << (k.passes_everywhere ? "yes" : "no") << " |";
    out << "\n";
  }
  std::vector<std::string> passing;
  for (const CompareRank& k : r.ranking) {
    if (k.passes_everywhere) passing.push_back(job.variants[k.variant].name);
  }
  out << "\n"
      << (passing.empty()
              ? std::string("No variant meets every requirement on every scenario.")
              : "Meet every requirement on every scenario: " + join(passing, ", ") + ".")
      << "\n";
}

// What each tuned variant was tuned to.
void compare_tunings_markdown(std::ostream& out, const CompareJob& job, const CompareResult& r) {
  for (std::size_t v = 0; v < r.tunings.size(); ++v) {
    const CompareTuning& t = r.tunings[v];
    if (!job.variants[v].tuned) continue;
    out << "\nTuned '" << markdown_cell(job.variants[v].name) << "': ";
    if (!t.failure.empty()) {
      out << markdown_cell(t.failure) << "\n";
      continue;
    }
    std::vector<std::string> values;
    for (const auto& [key, x] : t.values) values.push_back(key + " = " + format_number(x, 6));
    out << markdown_cell(join(values, ", ")) << " (" << (t.feasible ? "feasible" : "infeasible")
        << ", objective " << format_number(t.objective, 4) << ", " << t.evaluations
        << " evaluations)\n";
  }
}

nlohmann::json compare_row_json(const CompareJob& job, const CompareRow& row) {
  nlohmann::json j = {{"variant", job.variants[row.variant].name},
                      {"scenario", job.setup.scenarios[row.scenario].name},
                      {"unset", row.unset},
                      {"set", row.set},
                      {"stable", row.stable()},
                      {"status", status(row)},
                      {"design", row_word(job.setup.scenarios[row.scenario].design)},
                      {"design_fingerprint", row.design}};
  if (row.failure.empty()) {
    j["outcome"] = std::string(to_string(row.result.outcome));
    j["t_end"] = row.result.t_end;
    j["verdict"] = verdict_json(*row.verdict);
    j["metrics"] = metrics_json(row.result.metrics);
  } else {
    j["outcome"] = "failed";
    j["failure"] = row.failure;
  }
  return j;
}

nlohmann::json compare_ranking_json(const CompareJob& job, const CompareResult& r) {
  nlohmann::json ranking = nlohmann::json::array();
  for (const CompareRank& k : r.ranking) {
    ranking.push_back(
        {{"variant", job.variants[k.variant].name},
         {"worst", k.worst ? nlohmann::json(*k.worst) : nlohmann::json()},
         {"worst_scenario",
          k.worst ? nlohmann::json(job.setup.scenarios[k.worst_scenario].name) : nlohmann::json()},
         {"stable_everywhere", k.stable_everywhere},
         {"passes_everywhere", k.passes_everywhere}});
  }
  return ranking;
}

nlohmann::json compare_tunings_json(const CompareJob& job, const CompareResult& r) {
  nlohmann::json tunings = nlohmann::json::object();
  for (std::size_t v = 0; v < r.tunings.size(); ++v) {
    if (!job.variants[v].tuned) continue;
    const CompareTuning& t = r.tunings[v];
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [key, x] : t.values) values[key] = x;
    tunings[job.variants[v].name] = {{"values", values},
                                     {"feasible", t.feasible},
                                     {"objective", t.objective},
                                     {"evaluations", t.evaluations},
                                     {"failure", t.failure}};
  }
  return tunings;
}

}  // namespace

std::string compare_markdown(const CompareJob& job, const CompareResult& r) {
  std::ostringstream out;
  compare_intro_markdown(out, job, r);
  // Passing is being stable when no cell requires a bound: one column, said once.
  const bool bounded = any_bound(r);
  compare_rows_markdown(out, job, r, bounded);
  compare_ranking_markdown(out, job, r, bounded);
  compare_tunings_markdown(out, job, r);
  return out.str();
}

std::string compare_csv(const CompareJob& job, const CompareResult& r) {
  std::string out = "variant,scenario,stable,passed,outcome";
  for (const std::string& m : job.setup.metrics) out += "," + csv_field(m);
  out += ",status\n";
  for (const CompareRow& row : r.rows) {
    out += csv_field(job.variants[row.variant].name) + "," +
           csv_field(job.setup.scenarios[row.scenario].name) + "," + (row.stable() ? "1" : "0") +
           "," + (row.verdict && row.verdict->passed() ? "1" : "0") + "," +
           (row.failure.empty() ? std::string(to_string(row.result.outcome)) : "failed");
    for (const std::string& m : job.setup.metrics) {
      out += ",";
      if (const std::optional<double> v = value(row, m)) {
        append_round_trip(out, *v);
      }
    }
    out += "," + csv_field(status(row)) + "\n";
  }
  return out;
}

nlohmann::json compare_json(const CompareJob& job, const CompareResult& r) {
  nlohmann::json axes = nlohmann::json::array();
  for (const CompareAxis& a : job.setup.axes) {
    nlohmann::json names = nlohmann::json::array();
    for (const CompareChoice& c : a.choices) names.push_back(c.name);
    axes.push_back({{"name", a.name}, {"variants", names}});
  }
  nlohmann::json scenarios = nlohmann::json::array();
  nlohmann::json designs = nlohmann::json::object();
  for (const CompareChoice& c : job.setup.scenarios) {
    scenarios.push_back(c.name);
    designs[c.name] = describe(c.design);
  }
  nlohmann::json rows = nlohmann::json::array();
  for (const CompareRow& row : r.rows) rows.push_back(compare_row_json(job, row));
  return {{"config_source", job.config_source},
          {"title", job.title},
          {"axes", axes},
          {"scenarios", scenarios},
          {"scenario_designs", designs},
          {"rank_by", job.setup.rank_by},
          {"metrics", job.setup.metrics},
          {"complete", r.complete},
          {"flights_per_cell", 1},
          {"passed_is_stable", !any_bound(r)},
          {"rows", rows},
          {"ranking", compare_ranking_json(job, r)},
          {"tunings", compare_tunings_json(job, r)}};
}

}  // namespace smc::report
