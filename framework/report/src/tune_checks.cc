#include <smc/report/tune_checks.h>

#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <smc/study/statistics.h>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace smc::report {

using namespace smc::compose;

namespace {

std::string percent(double fraction) {
  return format_number(100.0 * fraction, 3) + "%";
}

double rate(std::size_t passed, std::size_t flights) {
  return flights > 0 ? static_cast<double>(passed) / static_cast<double>(flights) : 0.0;
}

nlohmann::json count_json(std::size_t passed, std::size_t flights) {
  const study::Interval ci = study::wilson_interval(passed, flights);
  return {{"passed", passed},
          {"flights", flights},
          {"pass_rate", rate(passed, flights)},
          {"wilson_95", {ci.lower, ci.upper}}};
}

// "13/20 = 65% (43–82%)"
std::string count_cell(std::size_t passed, std::size_t flights) {
  const study::Interval ci = study::wilson_interval(passed, flights);
  return std::to_string(passed) + "/" + std::to_string(flights) + " = " +
         percent(rate(passed, flights)) + " (" + percent(ci.lower) + "–" + percent(ci.upper) + ")";
}

std::string realizations_text(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " realization" : " realizations");
}

std::string move_text(const TuneJob& job, const study::CliffMove& m) {
  return "`" + job.setup.spec.variables[m.variable].key + "` " + m.how + " (" +
         format_number(m.from, 4) + " → " + format_number(m.to, 4) + ")";
}

std::vector<std::string> validation_warnings(const study::TuneResult& r) {
  std::vector<std::string> out;
  if (r.validation) {
    const study::Validation& v = *r.validation;
    for (const study::ScenarioValidation& s : v.scenarios) {
      if (rate(s.passed, s.flights) >= kValidationPassRate) continue;
      if (s.noisy) {
        out.push_back("tuned on " + realizations_text(v.tuned_on) + ", passes '" + s.name +
                      "' on " + std::to_string(s.passed) + " of " + std::to_string(s.flights) +
                      " fresh ones: overfit; raise noise_realizations");
      } else {
        out.push_back("scenario '" + s.name +
                      "' (no noise) fails its one deterministic flight at the tuned point");
      }
    }
  }
  return out;
}

}  // namespace

std::vector<std::string> tuning_warnings(const TuneJob& job, const study::TuneResult& r) {
  std::vector<std::string> out = validation_warnings(r);
  // The gentle flips by constraint, each with its scenarios (once each, in order met).
  std::vector<std::pair<std::size_t, std::vector<std::string>>> gentle;
  double most = 0.0;
  for (const study::Cliff& c : r.cliffs) {
    const std::string& scenario = r.best.scenarios[c.scenario].name;
    if (c.neighbour > kSteepMiss) {
      out.push_back("cliff: '" + job.constraint_names[c.constraint] + "' on '" + scenario +
                    "' holds at the optimum (margin " + format_number(c.margin, 3) +
                    ") and misses by " + percent(c.neighbour) + " of its bound when " +
                    move_text(job, c.move));
      continue;
    }
    most = std::max(most, c.neighbour);
    auto it = std::find_if(gentle.begin(), gentle.end(),
                           [&](const auto& g) { return g.first == c.constraint; });
    if (it == gentle.end()) it = gentle.insert(gentle.end(), {c.constraint, {}});
    if (std::find(it->second.begin(), it->second.end(), scenario) == it->second.end()) {
      it->second.push_back(scenario);
    }
  }
  if (!gentle.empty()) {
    std::vector<std::string> parts;
    for (const auto& [constraint, scenarios] : gentle) {
      parts.push_back("'" + job.constraint_names[constraint] + "' (on " + join(scenarios) + ")");
    }
    out.push_back("no margin: " + join(parts, ", ") +
                  (parts.size() == 1 && gentle.front().second.size() == 1 ? " holds" : " hold") +
                  " at the optimum and fail one step from it (±5% of a value or ±1% of a range) "
                  "by at most " +
                  percent(most) + " of the bound (report.md, \"Cliffs\")");
  }
  return out;
}

nlohmann::json validation_json(const TuneJob& job, const study::TuneResult& r) {
  if (!r.validation) return nullptr;
  const study::Validation& v = *r.validation;
  nlohmann::json scenarios = nlohmann::json::array();
  for (std::size_t k = 0; k < v.scenarios.size(); ++k) {
    const study::ScenarioValidation& s = v.scenarios[k];
    nlohmann::json constraints = nlohmann::json::object();
    for (std::size_t j = 0; j < s.constraint_passed.size(); ++j) {
      nlohmann::json c = count_json(s.constraint_passed[j], s.flights);
      c["worst_margin"] = s.worst[j];
      constraints[job.constraint_names[j]] = c;
    }
    nlohmann::json seeds = nlohmann::json::array();
    for (std::size_t i = 0; s.noisy && i < s.flights; ++i) {
      seeds.push_back(job.scenarios->seed(k, v.first + i).value_or(0));
    }
    nlohmann::json row = count_json(s.passed, s.flights);
    row["name"] = s.name;
    row["noise"] = s.noisy;
    row["flown"] = s.noisy ? "fresh noise realizations"
                           : "one deterministic flight (no noise): the flight tuned on";
    row["noise_seeds"] = seeds;
    row["constraints"] = constraints;
    scenarios.push_back(row);
  }
  return {{"tuned_on", v.tuned_on},       {"realizations", v.realizations},
          {"first_realization", v.first}, {"threshold", kValidationPassRate},
          {"scenarios", scenarios},       {"warnings", validation_warnings(r)}};
}

nlohmann::json cliffs_json(const TuneJob& job, const study::TuneResult& r) {
  if (r.moves.empty() && r.cliffs.empty()) return nullptr;
  const auto move_json = [&](const study::CliffMove& m) {
    return nlohmann::json{{"variable", job.setup.spec.variables[m.variable].key},
                          {"move", m.how},
                          {"from", m.from},
                          {"to", m.to}};
  };
  nlohmann::json moves = nlohmann::json::array();
  for (const study::CliffMove& m : r.moves) moves.push_back(move_json(m));
  nlohmann::json flips = nlohmann::json::array();
  for (const study::Cliff& c : r.cliffs) {
    nlohmann::json f = move_json(c.move);
    f["scenario"] = r.best.scenarios[c.scenario].name;
    f["constraint"] = job.constraint_names[c.constraint];
    f["margin"] = c.margin;
    f["neighbour_margin"] = c.neighbour;
    f["steep"] = c.neighbour > kSteepMiss;
    flips.push_back(f);
  }
  return {{"neighbours", moves}, {"flips", flips}, {"steep_miss", kSteepMiss}};
}

nlohmann::json binding_json(const TuneJob& job, const study::TuneResult& r) {
  const std::optional<study::Binding> b = study::binding(r.best);
  if (!b) return nullptr;
  return {{"constraint", job.constraint_names[b->constraint]},
          {"scenario", r.best.scenarios[b->scenario].name},
          {"margin", b->margin},
          {"slack", -b->margin}};
}

std::string binding_markdown(const TuneJob& job, const study::TuneResult& r) {
  const std::optional<study::Binding> b = study::binding(r.best);
  // The least slack, whether or not it binds.
  const std::optional<study::Binding> least = study::binding(r.best, study::kPenalty);
  if (!least) return "";
  const std::string where = "'" + job.constraint_names[least->constraint] + "' on '" +
                            r.best.scenarios[least->scenario].name + "'";
  if (!b) {
    return "Nothing binds: every constraint has more than " + percent(study::kBindingSlack) +
           " slack; the least is " + where + " (" + percent(-least->margin) + ").\n\n";
  }
  if (b->margin > job.setup.spec.optimizer.tolerance) {
    return "Binding: " + where + ", violated by " + percent(b->margin) + " of its bound.\n\n";
  }
  return "Binding: " + where + ", with " + percent(std::max(0.0, -b->margin)) + " slack.\n\n";
}

std::string validation_markdown(const TuneJob& job, const study::TuneResult& r) {
  if (!r.validation) return "";
  const study::Validation& v = *r.validation;
  std::ostringstream md;
  md << "\n## Validation on fresh noise\n\nThe tuned point flown on " << v.realizations
     << " fresh noise realizations per scenario (realizations " << v.first << " to "
     << v.first + v.realizations - 1 << "; tuned on "
     << (v.tuned_on == 1 ? std::string("realization 0")
                         : "realizations 0 to " + std::to_string(v.tuned_on - 1))
     << "); a scenario without noise is one deterministic flight, the one it was "
        "tuned on. Flights that met each constraint, with the 95% Wilson score interval of the "
        "pass rate, and the worst margin over the flights (> 0: missed by that fraction of the "
        "bound).\n\n| scenario | flown | every constraint |";
  for (const std::string& name : job.constraint_names) md << " " << name << " |";
  md << "\n|---|---|---|";
  for (std::size_t j = 0; j < job.constraint_names.size(); ++j) md << "---|";
  md << "\n";
  for (const study::ScenarioValidation& s : v.scenarios) {
    md << "| " << s.name << " | "
       << (s.noisy ? std::to_string(s.flights) + " fresh" : std::string("1, no noise")) << " | "
       << count_cell(s.passed, s.flights) << " |";
    for (std::size_t passed : s.constraint_passed)
      md << " " << count_cell(passed, s.flights) << " |";
    md << "\n| | worst margin | |";
    for (double m : s.worst) md << " " << format_number(m, 3) << " |";
    md << "\n";
  }
  const std::vector<std::string> warnings = validation_warnings(r);
  md << "\n";
  if (warnings.empty()) {
    md << "Every scenario passes at least " << percent(kValidationPassRate) << " of its flights.\n";
  }
  for (const std::string& w : warnings) md << "**Warning**: " << w << ".\n\n";
  return md.str();
}

std::string cliffs_markdown(const TuneJob& job, const study::TuneResult& r) {
  if (r.moves.empty()) return "";
  std::ostringstream md;
  md << "\n## Cliffs next to the optimum\n\nThe tuned point re-flown with each variable moved by "
        "±5% of its value (not for a value at 0) and ±1% of its range, clamped to its bounds ("
     << r.moves.size() << " neighbours, on the realizations tuned on). ";
  if (r.cliffs.empty()) {
    md << "No constraint that holds at the optimum fails at a neighbour.\n";
    return md.str();
  }
  md << "Constraints that hold at the optimum and fail at a neighbour (margin: > 0 is missed, "
        "relative to the bound). A constraint active at the optimum fails a step past it by a "
        "little (it has no margin); a miss of more than "
     << percent(kSteepMiss)
     << " of the bound is steep: a cliff.\n\n| move | scenario | constraint | margin at the "
        "optimum | at the neighbour | |\n|---|---|---|---|---|---|\n";
  for (const study::Cliff& c : r.cliffs) {
    md << "| " << move_text(job, c.move) << " | " << r.best.scenarios[c.scenario].name << " | "
       << job.constraint_names[c.constraint] << " | " << format_number(c.margin, 4) << " | "
       << format_number(c.neighbour, 4) << " | " << (c.neighbour > kSteepMiss ? "**cliff**" : "")
       << " |\n";
  }
  return md.str();
}

}  // namespace smc::report
