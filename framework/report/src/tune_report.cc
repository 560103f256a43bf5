#include <smc/report/tune_report.h>

#include <smc/compose/tune_run.h>
#include <smc/compose/tune_worst.h>
#include <smc/report/tune_checks.h>
#include <smc/report/tune_pareto.h>

#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <cmath>
#include <sstream>

namespace smc::report {

using namespace smc::compose;

namespace {

nlohmann::json optional_number(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json point_json(const TuneJob& job, const study::PointScore& p) {
  const study::TuneSpec& spec = job.setup.spec;
  nlohmann::json values = nlohmann::json::object();
  for (std::size_t i = 0; i < p.values.size(); ++i) values[spec.variables[i].key] = p.values[i];
  nlohmann::json constraints = nlohmann::json::object();
  for (std::size_t j = 0; j < p.constraints.size(); ++j) {
    constraints[job.constraint_names[j]] = p.constraints[j];
  }
  nlohmann::json scenarios = nlohmann::json::array();
  for (const study::ScenarioScore& s : p.scenarios) {
    nlohmann::json terms = nlohmann::json::object();
    for (std::size_t t = 0; t < s.terms.size(); ++t) {
      terms[spec.objective[t].metric] = optional_number(s.terms[t]);
    }
    nlohmann::json checks = nlohmann::json::object();
    for (std::size_t j = 0; j < s.margins.size(); ++j) {
      nlohmann::json c = {{"margin", s.margins[j]},
                          {"met", s.margins[j] <= spec.optimizer.tolerance}};
      if (j >= 1 && j - 1 < s.values.size()) c["value"] = optional_number(s.values[j - 1]);
      checks[job.constraint_names[j]] = c;
    }
    scenarios.push_back({{"name", s.name},
                         {"failure", s.failure},
                         {"objective", s.objective},
                         {"terms", terms},
                         {"constraints", checks},
                         {"settled", s.settling.settled},
                         {"settle_reason", s.settling.reason}});
    // Each realization's objective and margins, when there are several.
    const std::size_t k = scenarios.size() - 1;
    if (k < p.flights.size() && p.flights[k].size() > 1) {
      nlohmann::json flights = nlohmann::json::array();
      for (const study::ScenarioScore& f : p.flights[k]) {
        nlohmann::json margins = nlohmann::json::object();
        for (std::size_t j = 0; j < f.margins.size(); ++j) {
          margins[job.constraint_names[j]] = f.margins[j];
        }
        flights.push_back(
            {{"objective", f.objective}, {"margins", margins}, {"failure", f.failure}});
      }
      scenarios.back()["realizations"] = flights;
    }
  }
  return {{"values", values},       {"objective", p.objective},   {"violation", p.violation},
          {"feasible", p.feasible}, {"constraints", constraints}, {"scenarios", scenarios}};
}

const char* aggregate_name(study::Aggregate a) {
  return a == study::Aggregate::kMax ? "max" : a == study::Aggregate::kMean ? "mean" : "mean+max";
}

std::string cell(double v) {
  return std::isfinite(v) ? format_number(v, 4) : "-";
}

std::string cell(const std::optional<double>& v) {
  return v ? cell(*v) : "never";
}

nlohmann::json tune_variables_json(const study::TuneSpec& spec, const study::TuneResult& r) {
  nlohmann::json variables = nlohmann::json::array();
  for (std::size_t i = 0; i < spec.variables.size(); ++i) {
    const study::TuneVariable& v = spec.variables[i];
    variables.push_back({{"key", v.key},
                         {"min", v.lower},
                         {"max", v.upper},
                         {"log", v.log},
                         {"start", r.start.values[i]},
                         {"value", r.best.values[i]}});
  }
  return variables;
}

nlohmann::json tune_objective_json(const TuneJob& job) {
  const study::TuneSpec& spec = job.setup.spec;
  nlohmann::json terms = nlohmann::json::array();
  for (const study::ObjectiveTerm& t : spec.objective) {
    terms.push_back({{"metric", t.metric}, {"weight", t.weight}, {"scale", t.scale}});
  }
  return {{"terms", terms},
          {"aggregate", aggregate_name(spec.aggregate)},
          {"max_weight", spec.max_weight},
          {"origin", job.setup.objective_origin}};
}

// The noise realizations and, per noisy scenario, their seeds.
nlohmann::json tune_noise_json(const TuneJob& job) {
  const study::TuneSpec& spec = job.setup.spec;
  nlohmann::json seeds = nlohmann::json::object();
  for (std::size_t k = 0; k < job.scenarios->size(); ++k) {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t i = 0; job.scenarios->noisy(k) && i < spec.realizations; ++i) {
      list.push_back(job.scenarios->seed(k, i).value_or(0));
    }
    seeds[job.scenarios->name(k)] = job.scenarios->noisy(k) ? list : nlohmann::json(nullptr);
  }
  return {{"realizations", spec.realizations}, {"seeds", seeds}};
}

nlohmann::json tune_optimizer_json(const study::OptimizerOptions& o, const study::TuneResult& r) {
  return {{"global", o.global},
          {"local", o.local},
          {"global_evaluations", o.global_evaluations},
          {"local_evaluations", o.local_evaluations},
          {"starts", o.starts},
          {"seed", o.seed},
          {"tolerance", o.tolerance},
          {"global_result", r.optimizer.global_result},
          {"local_result", r.optimizer.local_result},
          {"reported_x", r.optimizer.reported_x},
          {"reported_objective", r.optimizer.reported_objective}};
}

nlohmann::json tune_sensitivity_json(const TuneJob& job, const study::TuneResult& r) {
  nlohmann::json sensitivity = nlohmann::json::array();
  for (const study::Sensitivity& s : r.sensitivity) {
    nlohmann::json c = nlohmann::json::object();
    for (std::size_t k = 0; k < s.constraints.size(); ++k)
      c[job.constraint_names[k]] = s.constraints[k];
    sensitivity.push_back({{"variable", s.variable},
                           {"from", s.from},
                           {"to", s.to},
                           {"objective", s.objective},
                           {"constraints", c}});
  }
  return sensitivity;
}

nlohmann::json tune_history_json(const study::TuneSpec& spec, const study::TuneResult& r) {
  nlohmann::json history = nlohmann::json::array();
  for (const study::HistoryEntry& e : r.optimizer.history) {
    std::vector<double> values;
    for (std::size_t i = 0; i < e.x.size(); ++i)
      values.push_back(spec.variables[i].from_unit(e.x[i]));
    history.push_back({{"evaluation", e.evaluation},
                       {"stage", study::to_string(e.stage)},
                       {"values", values},
                       {"objective", e.value.objective},
                       {"violation", e.violation},
                       {"feasible", e.feasible}});
  }
  return history;
}

nlohmann::json tune_pareto_json(const ParetoSweep& pareto) {
  nlohmann::json points = nlohmann::json::array();
  for (const ParetoPoint& p : pareto.points) {
    points.push_back({{"bound", p.bound},
                      {"achieved", std::isfinite(p.achieved) ? nlohmann::json(p.achieved)
                                                             : nlohmann::json(nullptr)},
                      {"objective", p.best.objective},
                      {"feasible", p.best.feasible},
                      {"evaluations", p.evaluations},
                      {"values", p.best.values}});
  }
  return {{"metric", pareto.metric}, {"complete", pareto.complete}, {"points", points}};
}

nlohmann::json tune_worst_case_json(const TuneJob& job, const WorstCaseSearch& w) {
  nlohmann::json rounds = nlohmann::json::array();
  nlohmann::json keys = nlohmann::json::array();
  for (const UncertainParameter& p : job.setup.worst_case.box) {
    keys.push_back({{"key", p.key}, {"min", p.lower}, {"max", p.upper}});
  }
  for (const WorstCaseRound& round : w.rounds) {
    rounds.push_back({{"values", round.values},
                      {"parameters", round.parameters},
                      {"violation", round.violation},
                      {"evaluations", round.evaluations},
                      {"added", round.added}});
  }
  return {{"box", keys}, {"rounds", rounds}, {"stopped_because", w.stopped_because}};
}

// The report's opening: what is minimized, under which constraints, on which designs.
void tune_intro_markdown(std::ostream& md, const TuneJob& job, const study::TuneResult& r) {
  const study::TuneSpec& spec = job.setup.spec;
  md << "# Tuning of " << (job.title.empty() ? job.config_source : job.title) << "\n\n"
     << tuning_verdict(job, r) << ".\n\n";
  md << "Objective: " << job.setup.objective_origin << " (" << aggregate_name(spec.aggregate)
     << " over the scenarios); constraints from " << job.setup.constraints_origin
     << ", on every scenario.\n\n";
  std::vector<std::string> redesigned;
  for (const TuneScenario& s : job.setup.scenarios) {
    if (s.design == StudyDesign::kRedesigned) redesigned.push_back(s.name);
  }
  md << (redesigned.empty()
             ? "Every scenario is " + describe(StudyDesign::kNominal) + ".\n\n"
             : "Redesigned on the scenario's plant (redesign = true): " + join(redesigned, ", ") +
                   "; every other scenario is " + describe(StudyDesign::kNominal) + ".\n\n");
  if (spec.realizations > 1) {
    md << "Each scenario with noise is flown on the same " << spec.realizations
       << " noise realizations at every point (common random numbers): each constraint must "
          "hold on every one, and the objective takes the "
       << aggregate_name(spec.aggregate)
       << " over them as over the scenarios; a scenario's row below is its worst realization "
          "(its objective terms the mean over them).\n\n";
  }
}

void tune_variables_markdown(std::ostream& md, const study::TuneSpec& spec,
                             const study::TuneResult& r) {
  md << "| variable | start | tuned | range |\n|---|---|---|---|\n";
  for (std::size_t i = 0; i < spec.variables.size(); ++i) {
    const study::TuneVariable& v = spec.variables[i];
    md << "| `" << v.key << "` | " << cell(r.start.values[i]) << " | " << cell(r.best.values[i])
       << " | [" << format_number(v.lower) << ", " << format_number(v.upper) << "]"
       << (v.log ? " log" : "") << " |\n";
  }
}

// "Start against tuned, per scenario": objective, its terms and each constraint.
void tune_scenarios_markdown(std::ostream& md, const TuneJob& job, const study::TuneResult& r) {
  const study::TuneSpec& spec = job.setup.spec;
  md << "\n## Start against tuned, per scenario\n\n"
     << "| scenario | quantity | start | tuned | met (start / tuned) |\n|---|---|---|---|---|\n";
  const auto met = [&](double margin) {
    return margin <= spec.optimizer.tolerance ? "yes" : "**no**";
  };
  for (std::size_t k = 0; k < r.best.scenarios.size(); ++k) {
    const study::ScenarioScore& a = r.start.scenarios[k];
    const study::ScenarioScore& b = r.best.scenarios[k];
    md << "| " << b.name << " | objective | " << cell(a.objective) << " | " << cell(b.objective)
       << " | |\n";
    for (std::size_t t = 0; t < spec.objective.size(); ++t) {
      md << "| | `" << spec.objective[t].metric << "` | " << cell(a.terms[t]) << " | "
         << cell(b.terms[t]) << " | |\n";
    }
    for (std::size_t j = 0; j < job.constraint_names.size(); ++j) {
      const bool bound = j >= 1 && j - 1 < spec.constraints.size();
      md << "| | " << job.constraint_names[j] << " | "
         << (bound ? cell(a.values[j - 1]) : std::string()) << " | "
         << (bound ? cell(b.values[j - 1]) : std::string()) << " | " << met(a.margins[j]) << " / "
         << met(b.margins[j]) << " |\n";
    }
    if (!b.failure.empty()) md << "| | failure | | " << b.failure << " | |\n";
  }
}

void tune_sensitivity_markdown(std::ostream& md, const TuneJob& job, const study::TuneResult& r) {
  if (r.sensitivity.empty()) return;
  md << "\n## Sensitivity at the tuned point\n\nChange of the objective and of each constraint's "
        "margin (relative to its bound) when one variable moves by 10% (or by 1% of its range, "
        "when that is more).\n\n"
     << "| variable | from | to | objective |";
  for (const std::string& name : job.constraint_names) md << " " << name << " |";
  md << "\n|---|---|---|---|";
  for (std::size_t j = 0; j < job.constraint_names.size(); ++j) md << "---|";
  md << "\n";
  for (const study::Sensitivity& s : r.sensitivity) {
    md << "| `" << s.variable << "` | " << cell(s.from) << " | " << cell(s.to) << " | "
       << cell(s.objective) << " |";
    for (double c : s.constraints) md << " " << cell(c) << " |";
    md << "\n";
  }
}

void tune_pareto_markdown(std::ostream& md, const study::TuneSpec& spec,
                          const ParetoSweep& pareto) {
  md << "\n## Trade-off: the objective against `" << pareto.metric << "`\n\n"
     << "Tuned again with the bound at each value (pareto.csv, pareto.png).\n\n| bound | worst "
     << pareto.metric << " | objective | feasible |";
  for (const study::TuneVariable& v : spec.variables) md << " `" << v.key << "` |";
  md << "\n|---|---|---|---|";
  for (std::size_t i = 0; i < spec.variables.size(); ++i) md << "---|";
  md << "\n";
  for (const ParetoPoint& p : pareto.points) {
    md << "| " << cell(p.bound) << " | " << cell(p.achieved) << " | " << cell(p.best.objective)
       << " | " << (p.best.feasible ? "yes" : "**no**") << " |";
    for (double v : p.best.values) md << " " << cell(v) << " |";
    md << "\n";
  }
}

void tune_worst_case_markdown(std::ostream& md, const TuneJob& job, const WorstCaseSearch& w) {
  md << "\n## Worst case over the box\n\nEach round searched the box";
  for (const UncertainParameter& p : job.setup.worst_case.box) {
    md << " `" << p.key << "` in [" << format_number(p.lower) << ", " << format_number(p.upper)
       << "]";
  }
  md << " for the parameters the tuned controller violates most; the search stopped: "
     << w.stopped_because << ".\n\n| round | worst parameters | violation | scenario added |\n"
     << "|---|---|---|---|\n";
  for (std::size_t k = 0; k < w.rounds.size(); ++k) {
    const WorstCaseRound& round = w.rounds[k];
    std::vector<std::string> p;
    for (double v : round.parameters) p.push_back(cell(v));
    md << "| " << k + 1 << " | " << join(p, ", ") << " | " << cell(round.violation) << " | "
       << (round.added.empty() ? "none" : round.added) << " |\n";
  }
}

void tune_search_markdown(std::ostream& md, const TuneJob& job, const study::TuneResult& r) {
  const study::OptimizerOptions& o = job.setup.spec.optimizer;
  md << "\n## Search\n\n"
     << o.global << " ("
     << (r.optimizer.global_result.empty() ? "not run" : r.optimizer.global_result) << ") then "
     << o.local << " (" << (r.optimizer.local_result.empty() ? "not run" : r.optimizer.local_result)
     << "), seed " << o.seed << ": " << r.evaluations << " evaluations of " << job.scenarios->size()
     << " scenario(s) in " << format_number(r.seconds, 3) << " s, "
     << format_number(r.flight_seconds, 3) << " s of it flying the scenarios ("
     << (job.scenarios->direct() ? "each point designed on the prepared nominal model"
                                 : "configuration re-read per point")
     << ").\n";
}

}  // namespace

nlohmann::json tuning_json(const TuneJob& job, const study::TuneResult& r,
                           const TuneExtras& extras) {
  const study::TuneSpec& spec = job.setup.spec;
  nlohmann::json j;
  j["config"] = job.config_source;
  j["complete"] = r.complete;
  j["feasible"] = r.best.feasible;
  j["verdict"] = tuning_verdict(job, r);
  j["route"] = job.scenarios->direct() ? "direct" : "configuration";
  j["variables"] = tune_variables_json(spec, r);
  j["objective"] = tune_objective_json(job);
  j["constraints"] = {{"names", job.constraint_names}, {"origin", job.setup.constraints_origin}};
  std::vector<std::string> names;
  for (std::size_t k = 0; k < job.scenarios->size(); ++k) names.push_back(job.scenarios->name(k));
  j["scenarios"] = names;
  // What each scenario's flights fly: the nominal design on a varied truth, or a redesign.
  nlohmann::json designs = nlohmann::json::object();
  for (const TuneScenario& s : job.setup.scenarios) designs[s.name] = describe(s.design);
  j["scenario_designs"] = designs;
  j["start"] = point_json(job, r.start);
  j["best"] = point_json(job, r.best);
  j["binding"] = binding_json(job, r);
  j["noise"] = tune_noise_json(job);
  j["validation"] = validation_json(job, r);
  j["cliffs"] = cliffs_json(job, r);
  j["warnings"] = tuning_warnings(job, r);
  j["optimizer"] = tune_optimizer_json(spec.optimizer, r);
  j["evaluations"] = r.evaluations;
  j["seconds"] = r.seconds;
  j["flight_seconds"] = r.flight_seconds;
  j["sensitivity"] = tune_sensitivity_json(job, r);
  j["history"] = tune_history_json(spec, r);
  if (extras.pareto != nullptr) j["pareto"] = tune_pareto_json(*extras.pareto);
  if (const WorstCaseSearch* w = extras.worst_case) j["worst_case"] = tune_worst_case_json(job, *w);
  return j;
}

std::string tuning_report(const TuneJob& job, const study::TuneResult& r,
                          const TuneExtras& extras) {
  std::ostringstream md;
  tune_intro_markdown(md, job, r);
  md << binding_markdown(job, r);
  tune_variables_markdown(md, job.setup.spec, r);
  tune_scenarios_markdown(md, job, r);
  md << validation_markdown(job, r) << cliffs_markdown(job, r);
  tune_sensitivity_markdown(md, job, r);
  if (extras.pareto != nullptr) tune_pareto_markdown(md, job.setup.spec, *extras.pareto);
  if (const WorstCaseSearch* w = extras.worst_case) tune_worst_case_markdown(md, job, *w);
  tune_search_markdown(md, job, r);
  return md.str();
}

}  // namespace smc::report
