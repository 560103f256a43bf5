#include <nlopt.h>
#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <smc/study/optimize.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

namespace smc::study {

namespace {

using Clock = std::chrono::steady_clock;

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};
using Opt = std::unique_ptr<nlopt_opt_s, OptDeleter>;

// One minimize() call: the evaluation log, the budget of the current stage and the cache of
// the last point (NLopt asks for the objective and the constraints of a point separately).
struct Run {
  Run(const PointFunction& f_, const OptimizerOptions& o, const OptimizerObserver& obs,
      const std::atomic<bool>* flag, std::size_t constraints)
      : f(f_), options(o), observer(obs), stop(flag), m(constraints) {}

  const PointFunction& f;
  const OptimizerOptions& options;
  const OptimizerObserver& observer;
  const std::atomic<bool>* stop;
  std::size_t m;
  OptimizerResult result;
  Stage stage = Stage::kStart;
  int stage_used = 0;
  int stage_budget = 1;
  bool has_deadline = false;
  Clock::time_point deadline;
  nlopt_opt current = nullptr;
  bool out_of_budget = false;
  std::vector<double> cached_x;
  PointValue cached;

  bool must_stop() {
    if (stop != nullptr && stop->load()) result.stopped = true;
    if (has_deadline && Clock::now() >= deadline) result.timed_out = true;
    return result.stopped || result.timed_out;
  }

  // The value of x, evaluated at most once in a row; a penalty (not logged) once the stage is
  // over, with NLopt told to stop.
  const PointValue& value_at(const double* x, unsigned n) {
    if (!cached_x.empty() && std::equal(x, x + n, cached_x.begin())) return cached;
    if (stage_used >= stage_budget || must_stop()) {
      out_of_budget = stage_used >= stage_budget;
      if (current != nullptr) nlopt_force_stop(current);
      cached_x.clear();
      cached = {kPenalty, std::vector<double>(m, kPenalty)};
      return cached;
    }
    HistoryEntry e;
    e.x.assign(x, x + n);
    try {
      e.value = f(e.x);
    } catch (...) {
      e.value = {kPenalty, {}};
      e.value.constraints.assign(m, kPenalty);
    }
    e.value.constraints.resize(m, kPenalty);
    const auto finite = [](double v) {
      return std::isfinite(v) ? std::clamp(v, -kPenalty, kPenalty) : kPenalty;
    };
    e.value.objective = finite(e.value.objective);
    e.violation = 0.0;
    for (double& c : e.value.constraints) {
      c = finite(c);
      e.violation = std::max(e.violation, c);
    }
    e.feasible = e.violation <= options.tolerance;
    e.stage = stage;
    e.evaluation = static_cast<int>(result.history.size()) + 1;
    ++stage_used;
    if (result.history.empty() || better(e, result.best)) result.best = e;
    result.history.push_back(e);
    if (observer) {
      try {
        observer(e, result.best);
      } catch (...) {  // An observer's failure must not reach NLopt.
      }
    }
    cached_x = e.x;
    cached = e.value;
    return cached;
  }
};

double objective_callback(unsigned n, const double* x, double* /*grad*/, void* data) {
  return static_cast<Run*>(data)->value_at(x, n).objective;
}

void constraint_callback(unsigned m, double* out, unsigned n, const double* x, double* /*grad*/,
                         void* data) {
  const PointValue& v = static_cast<Run*>(data)->value_at(x, n);
  std::copy_n(v.constraints.begin(), m, out);
}

Opt create(nlopt_algorithm algorithm, unsigned n) {
  Opt o(nlopt_create(algorithm, n));
  if (!o)
    throw Error("NLopt could not create " + std::string(nlopt_algorithm_to_string(algorithm)));
  nlopt_set_lower_bounds1(o.get(), 0.0);
  nlopt_set_upper_bounds1(o.get(), 1.0);
  return o;
}

nlopt_algorithm algorithm_of(const std::string& name) {
  const int a = nlopt_algorithm_from_string(name.c_str());
  return static_cast<nlopt_algorithm>(a);
}

void check_algorithm(const std::string& name, const std::vector<std::string>& offered,
                     const std::string& what) {
  if (name == "none" || position_of(offered, name)) return;
  const bool nlopt_has = nlopt_algorithm_from_string(name.c_str()) >= 0;
  throw InvalidArgument(what + " '" + name + "': " +
                        (nlopt_has ? "NLopt has it, but smc does not offer it for tuning"
                                   : "NLopt has no such algorithm" + did_you_mean(name, offered)) +
                        "; give one of " + join(offered) + ", or none");
}

// Builds the stage's optimizer: `name` natively when it takes constraints (or there are none),
// else under AUGLAG with `name` as the subsidiary.
Opt stage_optimizer(Run& run, const std::string& name, unsigned n, int budget, bool local) {
  const nlopt_algorithm a = algorithm_of(name);
  const bool native = run.m == 0 || a == NLOPT_GN_ISRES || a == NLOPT_LN_COBYLA;
  const auto configure = [&](nlopt_opt o, int evaluations) {
    nlopt_set_maxeval(o, evaluations);
    // ISRES and CRS2 default to 20 (n + 1) and 10 (n + 1) points a generation, too many for a
    // budget of a few hundred: then about ten generations are run.
    const unsigned fit = static_cast<unsigned>(
        std::clamp(evaluations / 10, static_cast<int>(n) + 2, 20 * (static_cast<int>(n) + 1)));
    nlopt_set_population(o, run.options.population > 0 ? run.options.population : fit);
    if (local) {
      nlopt_set_initial_step1(o, run.options.local_step);
      nlopt_set_xtol_abs1(o, run.options.xtol);
    }
    if (run.has_deadline) {
      nlopt_set_maxtime(
          o, std::max(1e-3, std::chrono::duration<double>(run.deadline - Clock::now()).count()));
    }
  };
  Opt o = create(native ? a : NLOPT_AUGLAG, n);
  configure(o.get(), budget);
  if (!native) {
    Opt sub = create(a, n);
    // Each augmented-Lagrangian subproblem gets a quarter of the budget and the polish's xtol:
    // a few well-solved subproblems converge the multipliers (tested to 1e-6 on a quadratic).
    configure(sub.get(), std::max(1, budget / 4));
    if (!local) nlopt_set_xtol_abs1(sub.get(), run.options.xtol);
    nlopt_set_local_optimizer(o.get(), sub.get());
    if (local) nlopt_set_xtol_abs1(o.get(), run.options.xtol);
  }
  nlopt_set_min_objective(o.get(), objective_callback, &run);
  if (run.m > 0) {
    const std::vector<double> tol(run.m, run.options.tolerance * 0.1);
    nlopt_add_inequality_mconstraint(o.get(), static_cast<unsigned>(run.m), constraint_callback,
                                     &run, tol.data());
  }
  return o;
}

// Runs one NLopt optimization from x; returns its result code's name.
std::string run_stage(Run& run, const std::string& name, Stage stage, int budget,
                      std::vector<double> x, std::uint64_t seed) {
  const unsigned n = static_cast<unsigned>(x.size());
  run.stage = stage;
  run.stage_used = 0;
  run.stage_budget = budget;
  run.out_of_budget = false;
  run.cached_x.clear();
  Opt o = stage_optimizer(run, name, n, budget, stage == Stage::kLocal);
  run.current = o.get();
  nlopt_srand(static_cast<unsigned long>(seed));
  double f = 0.0;
  const nlopt_result code = nlopt_optimize(o.get(), x.data(), &f);
  run.current = nullptr;
  run.result.reported_x = x;
  run.result.reported_objective = f;
  if (code == NLOPT_FORCED_STOP && !run.result.stopped) {
    if (run.result.timed_out) return nlopt_result_to_string(NLOPT_MAXTIME_REACHED);
    if (run.out_of_budget) return nlopt_result_to_string(NLOPT_MAXEVAL_REACHED);
  }
  return nlopt_result_to_string(code);
}

}  // namespace

const std::vector<std::string>& global_algorithms() {
  static const std::vector<std::string> names{"GN_ISRES", "GN_DIRECT_L", "GN_CRS2_LM"};
  return names;
}

const std::vector<std::string>& local_algorithms() {
  static const std::vector<std::string> names{"LN_COBYLA", "LN_SBPLX"};
  return names;
}

const char* to_string(Stage stage) {
  switch (stage) {
    case Stage::kStart:
      return "start";
    case Stage::kGlobal:
      return "global";
    case Stage::kLocal:
      return "local";
  }
  return "?";
}

void validate(const OptimizerOptions& o) {
  check_algorithm(o.global, global_algorithms(), "global algorithm");
  check_algorithm(o.local, local_algorithms(), "local algorithm");
  if (o.global_evaluations < 1 || o.local_evaluations < 1) {
    throw InvalidArgument("an evaluation budget must be at least 1, got " +
                          std::to_string(std::min(o.global_evaluations, o.local_evaluations)));
  }
  if (o.starts < 1 || o.starts > o.global_evaluations) {
    throw InvalidArgument("starts must lie in [1, the global budget " +
                          std::to_string(o.global_evaluations) + "], got " +
                          std::to_string(o.starts));
  }
  if (!(o.max_time >= 0.0) || !std::isfinite(o.max_time)) {
    throw InvalidArgument("the time limit must be >= 0 seconds (0 for none)");
  }
  if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance)) {
    throw InvalidArgument("the feasibility tolerance must be > 0");
  }
  if (!(o.local_step > 0.0 && o.local_step <= 1.0) || !(o.xtol > 0.0 && o.xtol < 1.0)) {
    throw InvalidArgument("the local step must lie in (0, 1] and xtol in (0, 1)");
  }
}

bool better(const HistoryEntry& a, const HistoryEntry& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) return a.value.objective < b.value.objective;
  return a.violation < b.violation;
}

OptimizerResult minimize(const std::vector<double>& start, std::size_t constraints,
                         const PointFunction& f, const OptimizerOptions& options,
                         const OptimizerObserver& observer, const std::atomic<bool>* stop) {
  validate(options);
  if (start.empty()) throw InvalidArgument("minimize: give at least one variable");
  Run run(f, options, observer, stop, constraints);
  if (options.max_time > 0.0) {
    run.has_deadline = true;
    run.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(options.max_time));
  }
  std::vector<double> x0 = start;
  for (double& v : x0) v = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.5;
  run.stage_budget = 1;
  (void)run.value_at(x0.data(), static_cast<unsigned>(x0.size()));
  if (options.global != "none") {
    for (int k = 0; k < options.starts && !run.result.stopped && !run.result.timed_out; ++k) {
      const int share = options.global_evaluations / options.starts +
                        (k < options.global_evaluations % options.starts ? 1 : 0);
      run.result.global_result = run_stage(run, options.global, Stage::kGlobal, share,
                                           k == 0 ? x0 : run.result.best.x, options.seed + k);
    }
  }
  if (options.local != "none" && !run.result.stopped && !run.result.timed_out) {
    run.result.local_result = run_stage(run, options.local, Stage::kLocal,
                                        options.local_evaluations, run.result.best.x, options.seed);
  }
  return std::move(run.result);
}

}  // namespace smc::study
