#include <smc/base/bytes.h>
#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/parallel.h>
#include <smc/core/metric_paths.h>
#include <smc/study/score_codec.h>
#include <smc/study/tune.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <utility>

namespace smc::study {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// (m − b)/|b|, or m − b for b = 0; positive when the bound is missed.
double margin(const MetricBound& bound, double value) {
  const double scale = bound.value != 0.0 ? std::abs(bound.value) : 1.0;
  return (bound.at_most ? value - bound.value : bound.value - value) / scale;
}

ScenarioScore score_flight(const TuneSpec& spec, const std::string& name, const Flight& flight) {
  ScenarioScore s;
  s.name = name;
  s.settling = flight.settling;
  const std::size_t m = 1 + spec.constraints.size() + (spec.settled ? 1 : 0);
  const SimulationResult& r = flight.result;
  if (!flight.failure.empty() || !r.completed()) {
    s.failure = !flight.failure.empty()
                    ? flight.failure
                    : "did not complete (t = " + format_number(r.t_end, 4) + " s): " + r.message;
    const double t_final = r.metrics.duration > 0.0 ? r.metrics.duration : 0.0;
    const double reached =
        flight.failure.empty() && t_final > 0.0 ? std::clamp(r.t_end / t_final, 0.0, 1.0) : 0.0;
    s.objective = kFailedObjective * (2.0 - reached);
    s.terms.assign(spec.objective.size(), std::nullopt);
    s.values.assign(spec.constraints.size(), std::nullopt);
    s.margins.assign(m, kFailedMargin * (2.0 - reached));
    return s;
  }
  s.margins.push_back(-1.0);  // Completed.
  for (const ObjectiveTerm& t : spec.objective) {
    const std::optional<double> v = metric_value(r.metrics, t.metric);
    s.terms.push_back(v);
    // An undefined objective metric counts as a failed run's score.
    s.objective += v ? t.weight * *v / t.scale : kFailedObjective;
  }
  for (const MetricBound& b : spec.constraints) {
    const std::optional<double> v = metric_value(r.metrics, b.path);
    s.values.push_back(v);
    s.margins.push_back(v ? std::clamp(margin(b, *v), -kMarginLimit, kMarginLimit) : 1.0);
  }
  if (spec.settled) s.margins.push_back(std::min(flight.settling.excess, kMarginLimit) - 1.0);
  return s;
}

}  // namespace

double TuneVariable::to_unit(double value) const {
  const double u = log ? (std::log(value) - std::log(lower)) / (std::log(upper) - std::log(lower))
                       : (value - lower) / (upper - lower);
  return std::clamp(u, 0.0, 1.0);
}

double TuneVariable::from_unit(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  if (u == 0.0) return lower;
  if (u == 1.0) return upper;
  return log ? std::exp(std::log(lower) + u * (std::log(upper) - std::log(lower)))
             : lower + u * (upper - lower);
}

double TuneVariable::initial() const {
  return start ? *start : from_unit(0.5);
}

void validate(const TuneVariable& v) {
  const std::string who = "variable '" + v.key + "'";
  if (!std::isfinite(v.lower) || !std::isfinite(v.upper)) {
    throw InvalidArgument(who + ": the bounds must be finite numbers");
  }
  if (!(v.lower < v.upper)) {
    throw InvalidArgument(who + ": the lower bound " + format_number(v.lower) +
                          " must be below the upper bound " + format_number(v.upper));
  }
  if (v.log && v.lower <= 0.0) {
    throw InvalidArgument(who + ": a log scale needs bounds > 0, got min = " +
                          format_number(v.lower) + "; give min > 0 or log = false");
  }
  if (v.start && !(*v.start >= v.lower && *v.start <= v.upper)) {
    throw InvalidArgument(who + ": the start " + format_number(*v.start) + " lies outside [" +
                          format_number(v.lower) + ", " + format_number(v.upper) + "]");
  }
}

void validate(const ObjectiveTerm& t) {
  if (!(t.scale > 0.0) || !std::isfinite(t.scale)) {
    throw InvalidArgument("objective term '" + t.metric +
                          "': the scale must be > 0 (the metric's typical size, in its unit), "
                          "got " +
                          format_number(t.scale));
  }
  if (!(t.weight >= 0.0) || !std::isfinite(t.weight)) {
    throw InvalidArgument("objective term '" + t.metric + "': the weight must be >= 0, got " +
                          format_number(t.weight));
  }
}

void validate(const TuneSpec& spec) {
  if (spec.variables.empty()) throw InvalidArgument("give at least one variable to tune");
  std::set<std::string> keys;
  for (const TuneVariable& v : spec.variables) {
    if (!keys.insert(v.key).second)
      throw InvalidArgument("variable '" + v.key + "' is given twice");
    validate(v);
  }
  if (spec.objective.empty()) throw InvalidArgument("give at least one objective term");
  for (const ObjectiveTerm& t : spec.objective) validate(t);
  if (!(spec.max_weight >= 0.0) || !std::isfinite(spec.max_weight)) {
    throw InvalidArgument("the weight of the worst scenario must be >= 0");
  }
  validate(spec.optimizer);
  if (spec.realizations < 1) {
    throw InvalidArgument("noise_realizations must be at least 1 (1: the configured noise alone)");
  }
}

std::vector<std::string> constraint_names(const TuneSpec& spec) {
  std::vector<std::string> names{"completed"};
  for (const MetricBound& b : spec.constraints) names.push_back(b.text());
  if (spec.settled) names.emplace_back("settled");
  return names;
}

Runner::Task score_task(const TuneSpec& spec, const Scenarios& scenarios) {
  return [&spec, &scenarios](std::size_t, const std::string& input) {
    ByteReader in(input);
    const std::vector<double> values = in.get_doubles();
    const std::uint64_t k = in.get_size();
    const std::uint64_t realization = in.get_size();
    in.expect_done();
    if (k >= scenarios.size()) {
      throw InvalidArgument("score_task: scenario " + std::to_string(k) + " of " +
                            std::to_string(scenarios.size()));
    }
    ByteWriter out;
    encode(out, score_flight(spec, scenarios.name(k),
                             scenarios.fly(k, values, static_cast<std::size_t>(realization))));
    return out.take();
  };
}

namespace {

// Scenario k over its flights, as PointScore::scenarios describes.
ScenarioScore combine(const TuneSpec& spec, const std::vector<ScenarioScore>& flights) {
  if (flights.size() == 1) return flights.front();
  ScenarioScore s;
  s.name = flights.front().name;
  double sum = 0.0, worst = -kPenalty;
  for (const ScenarioScore& f : flights) {
    sum += f.objective;
    worst = std::max(worst, f.objective);
  }
  const double n = static_cast<double>(flights.size());
  s.objective = spec.aggregate == Aggregate::kMax    ? worst
                : spec.aggregate == Aggregate::kMean ? sum / n
                                                     : sum / n + spec.max_weight * worst;
  for (std::size_t t = 0; t < flights.front().terms.size(); ++t) {
    std::optional<double> mean = 0.0;
    for (const ScenarioScore& f : flights) {
      if (!mean || !f.terms[t]) {
        mean.reset();
      } else {
        *mean += *f.terms[t] / n;
      }
    }
    s.terms.push_back(mean);
  }
  s.margins = flights.front().margins;
  s.values = flights.front().values;
  s.settling = flights.front().settling;
  for (std::size_t r = 0; r < flights.size(); ++r) {
    const ScenarioScore& f = flights[r];
    if (s.failure.empty() && !f.failure.empty()) {
      s.failure = "realization " + std::to_string(r) + ": " + f.failure;
    }
    for (std::size_t j = 0; j < f.margins.size(); ++j) {
      if (f.margins[j] <= s.margins[j]) continue;
      s.margins[j] = f.margins[j];
      if (j >= 1 && j - 1 < s.values.size()) s.values[j - 1] = f.values[j - 1];
    }
    if (f.settling.excess > s.settling.excess) s.settling = f.settling;
  }
  return s;
}

std::vector<std::vector<std::size_t>> tuning_realizations(const TuneSpec& spec,
                                                          const Scenarios& scenarios) {
  std::vector<std::vector<std::size_t>> out(scenarios.size());
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    const std::size_t n = scenarios.noisy(k) ? spec.realizations : 1;
    for (std::size_t r = 0; r < n; ++r) out[k].push_back(r);
  }
  return out;
}

}  // namespace

PointScore score(const TuneSpec& spec, const Scenarios& scenarios,
                 const std::vector<double>& values, const Runner* runner) {
  return score_on(spec, scenarios, values, tuning_realizations(spec, scenarios), runner);
}

PointScore score_on(const TuneSpec& spec, const Scenarios& scenarios,
                    const std::vector<double>& values,
                    const std::vector<std::vector<std::size_t>>& realizations,
                    const Runner* runner) {
  const std::size_t n = scenarios.size();
  if (realizations.size() != n) {
    throw InvalidArgument("score_on: " + std::to_string(realizations.size()) +
                          " lists of realizations for " + std::to_string(n) + " scenarios");
  }
  // Flight i is scenario which[i].first on realization which[i].second.
  std::vector<std::pair<std::size_t, std::size_t>> which;
  PointScore p;
  p.values = values;
  p.flights.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (realizations[k].empty()) {
      throw InvalidArgument("score_on: no realization for scenario '" + scenarios.name(k) + "'");
    }
    for (std::size_t r : realizations[k]) which.emplace_back(k, r);
    p.flights[k].resize(realizations[k].size());
  }
  std::vector<std::size_t> first(n, 0);  // Index of scenario k's first flight.
  for (std::size_t i = which.size(); i-- > 0;) first[which[i].first] = i;
  // One thread per flight by default, up to four per core: flights take about equally long,
  // so three on two cores finish in 1.5 flight times rather than 2.
  const ThreadRunner local(spec.threads != 0 ? spec.threads
                                             : std::min(which.size(), 4 * default_threads()));
  (void)(runner != nullptr ? *runner : local)
      .map(
          0, which.size(), score_task(spec, scenarios),
          [&](std::size_t i) {
            ByteWriter input;
            input.put_doubles(values);
            input.put_size(which[i].first);
            input.put_size(which[i].second);
            return input.take();
          },
          [&](std::size_t i, std::string&& bytes) {
            ByteReader in(bytes);
            const std::size_t k = which[i].first;
            p.flights[k][i - first[k]] = decode_score(in);
            in.expect_done();
          });
  p.scenarios.reserve(n);
  for (std::size_t k = 0; k < n; ++k) p.scenarios.push_back(combine(spec, p.flights[k]));
  // The objective over every flight as over scenarios: the worst flight, the mean over
  // scenarios of each one's mean over its flights.
  double sum = 0.0, worst = -kPenalty;
  p.constraints.assign(1 + spec.constraints.size() + (spec.settled ? 1 : 0), -kPenalty);
  for (const std::vector<ScenarioScore>& flights : p.flights) {
    double mean = 0.0;
    for (const ScenarioScore& s : flights) {
      mean += s.objective / static_cast<double>(flights.size());
      worst = std::max(worst, s.objective);
      for (std::size_t j = 0; j < p.constraints.size(); ++j) {
        p.constraints[j] = std::max(p.constraints[j], s.margins[j]);
      }
    }
    sum += flights.size() == 1 ? flights.front().objective : mean;
  }
  const double mean = sum / static_cast<double>(n);
  p.objective = spec.aggregate == Aggregate::kMax    ? worst
                : spec.aggregate == Aggregate::kMean ? mean
                                                     : mean + spec.max_weight * worst;
  for (double c : p.constraints) p.violation = std::max(p.violation, c);
  p.feasible = p.violation <= spec.optimizer.tolerance;
  return p;
}

Validation validate_point(const TuneSpec& spec, const Scenarios& scenarios,
                          const std::vector<double>& values, std::size_t validation,
                          const Runner* runner) {
  Validation v;
  v.tuned_on = spec.realizations;
  v.realizations = validation;
  v.first = spec.realizations;
  if (validation == 0) return v;
  std::vector<std::vector<std::size_t>> fresh(scenarios.size());
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    if (!scenarios.noisy(k)) {
      fresh[k] = {0};
      continue;
    }
    for (std::size_t r = 0; r < validation; ++r) fresh[k].push_back(spec.realizations + r);
  }
  const PointScore p = score_on(spec, scenarios, values, fresh, runner);
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    ScenarioValidation s;
    s.name = scenarios.name(k);
    s.noisy = scenarios.noisy(k);
    s.flights = p.flights[k].size();
    s.constraint_passed.assign(p.constraints.size(), 0);
    s.worst = p.scenarios[k].margins;
    for (const ScenarioScore& f : p.flights[k]) {
      bool all = true;
      for (std::size_t j = 0; j < f.margins.size(); ++j) {
        const bool met = f.margins[j] <= spec.optimizer.tolerance;
        s.constraint_passed[j] += met ? 1 : 0;
        all = all && met;
      }
      s.passed += all ? 1 : 0;
    }
    v.scenarios.push_back(std::move(s));
  }
  return v;
}

std::vector<CliffMove> cliff_moves(const TuneSpec& spec, const std::vector<double>& values) {
  std::vector<CliffMove> moves;
  for (std::size_t i = 0; i < spec.variables.size() && i < values.size(); ++i) {
    const TuneVariable& var = spec.variables[i];
    const double v = values[i];
    const double range = var.upper - var.lower;
    const std::vector<std::pair<std::string, double>> steps{{"+5% of value", 0.05 * std::abs(v)},
                                                            {"-5% of value", -0.05 * std::abs(v)},
                                                            {"+1% of range", 0.01 * range},
                                                            {"-1% of range", -0.01 * range}};
    const std::size_t before = moves.size();
    for (const auto& [how, step] : steps) {
      if (step == 0.0) continue;  // A value at 0 has no value-relative move.
      const double to = std::clamp(v + step, var.lower, var.upper);
      if (to == v) continue;
      bool seen = false;
      for (std::size_t m = before; m < moves.size(); ++m) seen = seen || moves[m].to == to;
      if (!seen) moves.push_back({i, how, v, to});
    }
  }
  return moves;
}

TuneResult tune(const TuneSpec& spec, const Scenarios& scenarios, const TuneObserver& observer,
                const std::atomic<bool>* stop, const Runner* runner) {
  validate(spec);
  if (scenarios.size() == 0) throw InvalidArgument("give at least one scenario");
  const Clock::time_point t0 = Clock::now();
  TuneResult out;
  const auto to_values = [&](const std::vector<double>& x) {
    std::vector<double> v(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) v[i] = spec.variables[i].from_unit(x[i]);
    return v;
  };
  const auto flown = [&](const std::vector<double>& values) {
    const Clock::time_point t = Clock::now();
    PointScore p = score(spec, scenarios, values, runner);
    out.flight_seconds += seconds_since(t);
    return p;
  };
  std::vector<double> x0;
  for (const TuneVariable& v : spec.variables) x0.push_back(v.to_unit(v.initial()));
  out.start = flown(to_values(x0));  // Throws here for a bad metric path.
  const PointFunction f = [&](const std::vector<double>& x) {
    const PointScore p = x == x0 ? out.start : flown(to_values(x));
    return PointValue{p.objective, p.constraints};
  };
  out.optimizer = minimize(x0, out.start.constraints.size(), f, spec.optimizer, observer, stop);
  out.evaluations = static_cast<int>(out.optimizer.history.size());
  out.complete = !out.optimizer.stopped;
  // Re-fly the best point: its scores are the ones reported, not a cached value. Stopped
  // before the search scored anything, the best point is the start.
  out.best = out.optimizer.history.empty() ? out.start : flown(to_values(out.optimizer.best.x));
  if (spec.sensitivity && out.complete) {
    for (std::size_t i = 0; i < spec.variables.size(); ++i) {
      const TuneVariable& var = spec.variables[i];
      const double v = out.best.values[i];
      // 10% of the value, but at least 1% of the range (a value at 0 still moves); downwards
      // at the upper bound.
      const double step = std::max(0.1 * std::abs(v), 0.01 * (var.upper - var.lower));
      const double to = v + step <= var.upper ? v + step : v - step;
      std::vector<double> changed = out.best.values;
      changed[i] = to;
      const PointScore p = flown(changed);
      Sensitivity s{var.key, v, to, p.objective - out.best.objective, {}};
      for (std::size_t j = 0; j < p.constraints.size(); ++j) {
        s.constraints.push_back(p.constraints[j] - out.best.constraints[j]);
      }
      out.sensitivity.push_back(std::move(s));
    }
  }
  // Stopped after the search, the checks not yet run are left out.
  const auto stopped = [&] { return stop != nullptr && stop->load(); };
  if (spec.validation > 0 && out.complete && !stopped()) {
    const Clock::time_point t = Clock::now();
    out.validation = validate_point(spec, scenarios, out.best.values, spec.validation, runner);
    out.flight_seconds += seconds_since(t);
  }
  if (spec.cliffs && out.complete && !stopped()) {
    const std::vector<CliffMove> moves = cliff_moves(spec, out.best.values);
    for (const CliffMove& move : moves) {
      if (stopped()) break;
      out.moves.push_back(move);
      std::vector<double> changed = out.best.values;
      changed[move.variable] = move.to;
      const PointScore p = flown(changed);
      for (std::size_t k = 0; k < p.scenarios.size(); ++k) {
        for (std::size_t j = 0; j < p.constraints.size(); ++j) {
          const double at = out.best.scenarios[k].margins[j];
          const double there = p.scenarios[k].margins[j];
          const double tolerance = spec.optimizer.tolerance;
          if (at <= tolerance && there > tolerance) out.cliffs.push_back({move, k, j, at, there});
        }
      }
    }
  }
  out.seconds = seconds_since(t0);
  return out;
}

std::optional<Binding> binding(const PointScore& p, double slack) {
  if (p.constraints.empty() || p.scenarios.empty()) return std::nullopt;
  Binding b;
  for (std::size_t c = 1; c < p.constraints.size(); ++c) {
    if (p.constraints[c] > p.constraints[b.constraint]) b.constraint = c;
  }
  for (std::size_t s = 1; s < p.scenarios.size(); ++s) {
    if (p.scenarios[s].margins[b.constraint] > p.scenarios[b.scenario].margins[b.constraint]) {
      b.scenario = s;
    }
  }
  b.margin = p.scenarios[b.scenario].margins[b.constraint];
  if (b.margin < -slack) return std::nullopt;  // Every constraint has more slack: none binds.
  return b;
}

}  // namespace smc::study
