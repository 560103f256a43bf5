// The tuner's checks of its own result on scenarios given as functions (no plant): what binds,
// the cliffs next to the optimum, the validation on fresh realizations, and how realizations
// enter the constraints and the objective. Every expected value is computed here from the
// functions' closed forms.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/verdict.h>
#include <smc/study/tune.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <mutex>
#include <set>
#include <utility>

namespace smc {
namespace {
namespace tune_checks_test {

// A completed 1 s run tracking "y" with the given error metrics.
study::Flight flight(double max_abs_error, double iae, double ise = 0.0) {
  study::Flight f;
  f.result.outcome = Outcome::kCompleted;
  f.result.t_end = 1.0;
  f.result.metrics.duration = 1.0;
  ErrorMetrics e;
  e.name = "y";
  e.max_abs = max_abs_error;
  e.iae = iae;
  e.ise = ise;
  f.result.metrics.tracking.push_back(e);
  f.settling.settled = true;
  return f;
}

using FlightFunction =
    std::function<study::Flight(std::size_t k, const std::vector<double>& values, std::size_t r)>;

// Scenarios given by a function; it records every (scenario, realization) flown.
class Functions : public study::Scenarios {
 public:
  Functions(std::vector<bool> noisy, FlightFunction f)
      : noisy_(std::move(noisy)), f_(std::move(f)) {}
  std::size_t size() const override { return noisy_.size(); }
  std::string name(std::size_t k) const override { return "s" + std::to_string(k); }
  bool noisy(std::size_t k) const override { return noisy_[k]; }
  study::Flight fly(std::size_t k, const std::vector<double>& values,
                    std::size_t r) const override {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      flown_.emplace_back(k, r);
    }
    return f_(k, values, r);
  }
  std::set<std::size_t> realizations(std::size_t k) const {
    std::set<std::size_t> out;
    for (const auto& [scenario, r] : flown_) {
      if (scenario == k) out.insert(r);
    }
    return out;
  }
  std::size_t flights(std::size_t k) const {
    return static_cast<std::size_t>(
        std::count_if(flown_.begin(), flown_.end(), [&](const auto& p) { return p.first == k; }));
  }
  void forget() { flown_.clear(); }

 private:
  std::vector<bool> noisy_;
  FlightFunction f_;
  mutable std::mutex mutex_;
  mutable std::vector<std::pair<std::size_t, std::size_t>> flown_;
};

// One variable v in [0, 10]; the objective tracking.y.ise; the constraints
// max_abs_error.y <= 1 and tracking.y.iae <= 2; no settled test.
study::TuneSpec spec(double start = 5.0) {
  study::TuneSpec s;
  study::TuneVariable v;
  v.key = "v";
  v.lower = 0.0;
  v.upper = 10.0;
  v.start = start;
  s.variables = {v};
  s.objective = {{"tracking.y.ise", 1.0, 1.0}};
  s.constraints = {parse_bound("max_abs_error.y <= 1"), parse_bound("tracking.y.iae <= 2")};
  s.settled = false;
  s.threads = 2;
  return s;
}

// (m − b)/|b| for b ≠ 0, as the manual defines a bound's margin.
double margin(double value, double bound) {
  return (value - bound) / std::abs(bound);
}

TEST(TuneChecks, BindingIsTheLeastSlackOnItsScenarioAndNoneAboveOnePercent) {
  // Rows: per scenario, (max_abs_error.y, tracking.y.iae) against the bounds (1, 2).
  const std::vector<std::vector<std::pair<double, double>>> cases{
      {{0.80, 1.50}, {0.95, 1.995}, {0.70, 1.0}},  // iae on s1 has 0.25% slack: binds.
      {{0.83, 1.38}, {0.69, 1.66}},                // 17% and 31% slack at least: none binds.
      {{0.999, 1.0}, {0.90, 1.0}},                 // max error on s0, 0.1% slack.
      {{0.50, 2.5}, {1.2, 1.0}},                   // violated: iae on s0 by 25%.
  };
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const auto& rows = cases[c];
    const Functions scenarios(std::vector<bool>(rows.size(), false),
                              [&](std::size_t k, const std::vector<double>&, std::size_t) {
                                return flight(rows[k].first, rows[k].second);
                              });
    const study::PointScore p = study::score(spec(), scenarios, {5.0});
    // The largest margin over (constraint, scenario), computed from the values; "completed"
    // (index 0) has margin −1 and never binds.
    double worst = -1.0;
    std::size_t constraint = 0, scenario = 0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const double m[2] = {margin(rows[k].first, 1.0), margin(rows[k].second, 2.0)};
      for (std::size_t j = 0; j < 2; ++j) {
        if (m[j] > worst) {
          worst = m[j];
          constraint = j + 1;
          scenario = k;
        }
      }
    }
    const std::optional<study::Binding> b = study::binding(p);
    if (worst < -0.01) {
      EXPECT_FALSE(b.has_value()) << "case " << c << ": names constraint " << b->constraint
                                  << " with margin " << b->margin;
      continue;
    }
    ASSERT_TRUE(b.has_value()) << "case " << c;
    EXPECT_EQ(b->constraint, constraint) << "case " << c;
    EXPECT_EQ(b->scenario, scenario) << "case " << c;
    EXPECT_NEAR(b->margin, worst, 1e-15) << "case " << c;
  }
}

TEST(TuneChecks, CliffMovesAreFivePercentOfTheValueAndOnePercentOfTheRangeClamped) {
  study::TuneSpec s = spec();
  study::TuneVariable zero{"zero", -1.0, 1.0, 0.0, false};
  study::TuneVariable top{"top", 1.0, 2.0, 2.0, false};
  study::TuneVariable near{"near", 0.0, 100.0, 99.5, false};
  s.variables = {s.variables[0], zero, top, near};
  const std::vector<study::CliffMove> moves = study::cliff_moves(s, {5.0, 0.0, 2.0, 99.5});
  std::vector<std::pair<std::size_t, double>> got;
  for (const study::CliffMove& m : moves) got.emplace_back(m.variable, m.to);
  const std::vector<std::pair<std::size_t, double>> expected{
      {0, 5.0 + 0.25}, {0, 5.0 - 0.25},   {0, 5.0 + 0.1},
      {0, 5.0 - 0.1},  {1, 0.02},         {1, -0.02},  // At 0: no move relative to the value.
      {2, 2.0 - 0.1},  {2, 2.0 - 0.01},  // At the upper bound: the upward moves clamp away.
      {3, 100.0},      {3, 99.5 - 4.975}, {3, 99.5 - 1.0},  // +5% and +1% both clamp to 100.
  };
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].first, expected[i].first) << i;
    EXPECT_NEAR(got[i].second, expected[i].second, 1e-12) << i;
  }
}

TEST(TuneChecks, EveryConstraintThatHoldsAtTheOptimumAndFailsAtANeighbourIsFlagged) {
  // s0: the max error jumps from 0.5 to 5 below v = 3.95; s1: the IAE jumps from 1 to 3 above
  // v = 4.3; s2 never fails. The search is off: the optimum is the start, v = 4.1.
  const auto error = [](double v) { return v >= 3.95 ? 0.5 : 5.0; };
  const auto iae = [](double v) { return v <= 4.3 ? 1.0 : 3.0; };
  const Functions scenarios({false, false, false},
                            [&](std::size_t k, const std::vector<double>& x, std::size_t) {
                              const double v = x[0];
                              return k == 0   ? flight(error(v), 1.0, v)
                                     : k == 1 ? flight(0.5, iae(v), v)
                                              : flight(0.5, 1.0, v);
                            });
  study::TuneSpec s = spec(4.1);
  s.optimizer.global = "none";
  s.optimizer.local = "none";
  const study::TuneResult r = study::tune(s, scenarios);
  ASSERT_TRUE(r.best.feasible);
  ASSERT_EQ(r.best.values[0], 4.1);
  // Expected: from the moves of the manual's rule, the ones that cross a jump.
  const std::vector<double> to{4.1 * 1.05, 4.1 * 0.95, 4.1 + 0.1, 4.1 - 0.1};
  std::vector<std::tuple<double, std::size_t, std::size_t>> expected;  // to, scenario, constraint
  for (double t : to) {
    if (error(t) > 1.0) expected.emplace_back(t, 0, 1);
    if (iae(t) > 2.0) expected.emplace_back(t, 1, 2);
  }
  ASSERT_EQ(expected.size(), 2U);  // 4.305 on s1 and 3.895 on s0; 4.2 and 4.0 hold.
  ASSERT_EQ(r.moves.size(), to.size());
  ASSERT_EQ(r.cliffs.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& [t, k, j] = expected[i];
    EXPECT_NEAR(r.cliffs[i].move.to, t, 1e-12) << i;
    EXPECT_EQ(r.cliffs[i].scenario, k) << i;
    EXPECT_EQ(r.cliffs[i].constraint, j) << i;
    EXPECT_LE(r.cliffs[i].margin, 0.0);
    EXPECT_GT(r.cliffs[i].neighbour, 0.0);
  }
}

// The error of realization r: 0.5 + (7r mod 10)/10, within 1 when 7r mod 10 ≤ 5.
double noisy_error(std::size_t r) {
  return 0.5 + static_cast<double>((7 * r) % 10) / 10.0;
}

TEST(TuneChecks, ValidationFliesOnlyFreshRealizationsAndCountsEachConstraint) {
  Functions scenarios({true, false}, [](std::size_t k, const std::vector<double>&, std::size_t r) {
    return k == 0 ? flight(noisy_error(r), 1.0 + 0.1 * static_cast<double>(r % 2))
                  : flight(0.5, 1.0);
  });
  study::TuneSpec s = spec();
  s.realizations = 3;
  const study::Validation v = study::validate_point(s, scenarios, {5.0}, 20);
  // Realizations 3..22 on the noisy scenario, none of the three tuned on; one flight of the other.
  std::set<std::size_t> fresh;
  for (std::size_t r = 3; r < 23; ++r) fresh.insert(r);
  EXPECT_EQ(scenarios.realizations(0), fresh);
  EXPECT_EQ(scenarios.flights(1), 1U);
  std::size_t error_passed = 0;
  double worst = -1e300;
  for (std::size_t r : fresh) {
    error_passed += noisy_error(r) <= 1.0 ? 1 : 0;
    worst = std::max(worst, margin(noisy_error(r), 1.0));
  }
  ASSERT_EQ(v.scenarios.size(), 2U);
  EXPECT_TRUE(v.scenarios[0].noisy);
  EXPECT_EQ(v.scenarios[0].flights, 20U);
  EXPECT_EQ(v.scenarios[0].passed, error_passed);  // The IAE holds on every one.
  EXPECT_EQ(v.scenarios[0].constraint_passed, (std::vector<std::size_t>{20, error_passed, 20}));
  ASSERT_EQ(v.scenarios[0].worst.size(), 3U);
  EXPECT_DOUBLE_EQ(v.scenarios[0].worst[1], worst);
  EXPECT_FALSE(v.scenarios[1].noisy);
  EXPECT_EQ(v.scenarios[1].flights, 1U);
  EXPECT_EQ(v.scenarios[1].passed, 1U);
  EXPECT_EQ(v.first, 3U);
}

TEST(TuneChecks, AConstraintHoldsOnEveryRealizationAndTheObjectiveAggregatesAsOverScenarios) {
  // Scenario k, realization r: error 0.2 (k + 1) + 0.1 r, ISE (objective) k + r².
  Functions scenarios({true, true, false},
                      [](std::size_t k, const std::vector<double>&, std::size_t r) {
                        const double kk = static_cast<double>(k), rr = static_cast<double>(r);
                        return flight(0.2 * (kk + 1) + 0.1 * rr, 1.0, kk + rr * rr);
                      });
  for (const study::Aggregate a :
       {study::Aggregate::kMax, study::Aggregate::kMean, study::Aggregate::kMeanPlusMax}) {
    study::TuneSpec s = spec();
    s.realizations = 4;
    s.aggregate = a;
    s.max_weight = 0.5;
    scenarios.forget();
    const study::PointScore p = study::score(s, scenarios, {5.0});
    EXPECT_EQ(scenarios.realizations(0), (std::set<std::size_t>{0, 1, 2, 3}));
    EXPECT_EQ(scenarios.flights(2), 1U);  // No noise: flown once.
    // The worst error: scenario 1 (0.4) on realization 3 (+0.3).
    EXPECT_DOUBLE_EQ(p.constraints[1], margin(0.4 + 0.3, 1.0));
    EXPECT_DOUBLE_EQ(*p.scenarios[1].values[0], 0.4 + 0.3);
    // Objective: per scenario the mean and max of k + r² over its realizations.
    const double mean0 = (0 + 1 + 4 + 9) / 4.0, mean1 = 1 + mean0, only2 = 2.0;
    const double worst = 1 + 9;
    const double mean = (mean0 + mean1 + only2) / 3.0;
    const double expected = a == study::Aggregate::kMax    ? worst
                            : a == study::Aggregate::kMean ? mean
                                                           : mean + 0.5 * worst;
    EXPECT_DOUBLE_EQ(p.objective, expected);
    ASSERT_EQ(p.flights[0].size(), 4U);
    EXPECT_DOUBLE_EQ(*p.scenarios[0].terms[0], mean0);  // A term: the mean over realizations.
  }
  // One realization is the aggregate over scenarios alone, as before realizations existed.
  study::TuneSpec one = spec();
  const study::PointScore p = study::score(one, scenarios, {5.0});
  EXPECT_DOUBLE_EQ(p.objective, 2.0);  // max(0, 1, 2) on realization 0.
}

TEST(TuneChecks, NoRealizationIsRefused) {
  study::TuneSpec s = spec();
  s.realizations = 0;
  EXPECT_THROW(study::validate(s), InvalidArgument);
}

}  // namespace tune_checks_test
}  // namespace
}  // namespace smc
