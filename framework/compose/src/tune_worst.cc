#include <smc/compose/tune_worst.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/study/optimize.h>

#include <smc/compose/tune_scenarios.h>

namespace smc::compose {

namespace {

// The base configuration with the tuned values and a point of the box, flown as a scenario.
class BoxFlight : public study::Scenarios {
 public:
  BoxFlight(const TuneJob& job, std::vector<double> values)
      : job_(job), tuned_(job.scenarios->tuned(values)) {}
  std::size_t size() const override { return 1; }
  std::string name(std::size_t) const override { return "box"; }
  // The tuned configuration's noise (the first scenario's seed): one realization.
  study::Flight fly(std::size_t, const std::vector<double>& p, std::size_t) const override {
    std::vector<std::pair<std::string, double>> settings;
    const std::vector<UncertainParameter>& box = job_.setup.worst_case.box;
    for (std::size_t i = 0; i < box.size(); ++i) settings.emplace_back(box[i].key, p[i]);
    return fly_configuration(tuned_, settings, job_.path, true);
  }

 private:
  const TuneJob& job_;
  Config tuned_;
};

std::vector<double> box_values(const WorstCaseSpec& w, const std::vector<double>& unit) {
  std::vector<double> p;
  for (std::size_t i = 0; i < w.box.size(); ++i) {
    p.push_back(w.box[i].lower + std::clamp(unit[i], 0.0, 1.0) * (w.box[i].upper - w.box[i].lower));
  }
  return p;
}

}  // namespace

WorstCaseRound search_box(const TuneJob& job, const std::vector<double>& values,
                          const std::atomic<bool>* stop) {
  const WorstCaseSpec& w = job.setup.worst_case;
  const BoxFlight flight(job, values);
  study::TuneSpec spec = job.setup.spec;
  spec.threads = 1;
  study::OptimizerOptions o;
  o.global = "GN_DIRECT_L";
  o.local = "LN_SBPLX";
  o.global_evaluations = std::max(1, 3 * w.evaluations / 4);
  o.local_evaluations = std::max(1, w.evaluations - o.global_evaluations - 1);
  o.local_step = 0.1;
  const study::PointFunction worst = [&](const std::vector<double>& u) {
    return study::PointValue{-study::score(spec, flight, box_values(w, u)).violation, {}};
  };
  const study::OptimizerResult r =
      study::minimize(std::vector<double>(w.box.size(), 0.5), 0, worst, o, {}, stop);
  WorstCaseRound round;
  round.values = values;
  round.parameters = box_values(w, r.best.x);
  round.violation = -r.best.value.objective;
  round.evaluations = static_cast<int>(r.history.size());
  return round;
}

study::TuneResult tune_worst_case(TuneJob& job, WorstCaseSearch& search,
                                  const study::TuneObserver& observer,
                                  const std::atomic<bool>* stop) {
  const WorstCaseSpec& w = job.setup.worst_case;
  // Every key of the box must fit the configuration: checked at the middle of its range.
  {
    Config c = *job.config;
    std::vector<std::string> keys;
    for (const UncertainParameter& p : w.box) {
      c.set(p.key, toml::value<double>(0.5 * (p.lower + p.upper)), "tune.worst_case.box");
      keys.push_back(p.key);
    }
    check_nominal_study(*job.config, keys, w.box.front().design, "tune.worst_case.box");
    try {
      (void)prepare_simulation(c, job.path);
    } catch (const Error& e) {
      throw ConfigError("tune.worst_case.box: " + std::string(e.what()));
    }
  }
  study::TuneResult result = run_tune(job, observer, stop);
  for (int k = 1;; ++k) {
    if (!result.complete) {
      search.stopped_because = "stopped";
      break;
    }
    if (!result.best.feasible) {  // More scenarios cannot make it feasible.
      search.stopped_because = "no feasible point on the scenarios so far";
      break;
    }
    WorstCaseRound round = search_box(job, result.best.values, stop);
    const bool violated = round.violation > job.setup.spec.optimizer.tolerance;
    if (violated && k <= w.rounds) {
      round.added = "worst_" + std::to_string(k);
      TuneScenario s{round.added, "tune.worst_case", {}, w.box.front().design};
      for (std::size_t i = 0; i < w.box.size(); ++i) {
        s.set.insert_or_assign(w.box[i].key, round.parameters[i]);
      }
      job.setup.scenarios.push_back(std::move(s));
      for (std::size_t i = 0; i < job.setup.spec.variables.size(); ++i) {
        job.setup.spec.variables[i].start = result.best.values[i];  // Warm start.
      }
      job.scenarios = std::make_shared<const ConfigScenarios>(*job.config, job.setup, job.path);
    }
    search.rounds.push_back(round);
    if (!violated) {
      search.stopped_because = "no violating point";
      break;
    }
    if (k > w.rounds) {
      search.stopped_because = "rounds used up";
      break;
    }
    result = run_tune(job, observer, stop);
  }
  return result;
}

}  // namespace smc::compose
