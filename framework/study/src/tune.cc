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
#include <set>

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
}

std::vector<std::string> constraint_names(const TuneSpec& spec) {
  std::vector<std::string> names{"completed"};
  for (const MetricBound& b : spec.constraints) names.push_back(b.text());
  if (spec.settled) names.emplace_back("settled");
  return names;
}

Runner::Task score_task(const TuneSpec& spec, const Scenarios& scenarios) {
  return [&spec, &scenarios](std::size_t k, const std::string& input) {
    ByteReader in(input);
    const std::vector<double> values = in.get_doubles();
    in.expect_done();
    ByteWriter out;
    encode(out, score_flight(spec, scenarios.name(k), scenarios.fly(k, values)));
    return out.take();
  };
}

PointScore score(const TuneSpec& spec, const Scenarios& scenarios,
                 const std::vector<double>& values, const Runner* runner) {
  const std::size_t n = scenarios.size();
  PointScore p;
  p.values = values;
  p.scenarios.resize(n);
  // One thread per scenario by default, up to four per core: scenarios take about equally
  // long, so three on two cores finish in 1.5 flight times rather than 2.
  const ThreadRunner local(spec.threads != 0 ? spec.threads : std::min(n, 4 * default_threads()));
  ByteWriter input;
  input.put_doubles(values);
  (void)(runner != nullptr ? *runner : local)
      .map(
          0, n, score_task(spec, scenarios), [&](std::size_t) { return input.bytes(); },
          [&](std::size_t k, std::string&& bytes) {
            ByteReader in(bytes);
            p.scenarios[k] = decode_score(in);
            in.expect_done();
          });
  double sum = 0.0, worst = -kPenalty;
  p.constraints.assign(1 + spec.constraints.size() + (spec.settled ? 1 : 0), -kPenalty);
  for (const ScenarioScore& s : p.scenarios) {
    sum += s.objective;
    worst = std::max(worst, s.objective);
    for (std::size_t j = 0; j < p.constraints.size(); ++j) {
      p.constraints[j] = std::max(p.constraints[j], s.margins[j]);
    }
  }
  const double mean = sum / static_cast<double>(n);
  p.objective = spec.aggregate == Aggregate::kMax    ? worst
                : spec.aggregate == Aggregate::kMean ? mean
                                                     : mean + spec.max_weight * worst;
  for (double c : p.constraints) p.violation = std::max(p.violation, c);
  p.feasible = p.violation <= spec.optimizer.tolerance;
  return p;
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
  out.seconds = seconds_since(t0);
  return out;
}

Binding binding(const PointScore& p) {
  Binding b;
  for (std::size_t c = 1; c < p.constraints.size(); ++c) {
    if (p.constraints[c] > p.constraints[b.constraint]) b.constraint = c;
  }
  for (std::size_t s = 1; s < p.scenarios.size(); ++s) {
    if (p.scenarios[s].margins[b.constraint] > p.scenarios[b.scenario].margins[b.constraint]) {
      b.scenario = s;
    }
  }
  b.margin = p.constraints.empty() ? 0.0 : p.constraints[b.constraint];
  return b;
}

}  // namespace smc::study
