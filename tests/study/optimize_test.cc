// The NLopt stages on problems whose constrained optimum is known in closed form.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/study/optimize.h>
#include <chrono>
#include <cmath>

#include "support/expect.h"

namespace smc {
namespace {

using ::testing::HasSubstr;

// min (x − 0.8)² + (y − 0.7)² subject to x + y ≤ 1: the projection of (0.8, 0.7) on the line,
// (0.55, 0.45), with the constraint active.
study::PointValue quadratic(const std::vector<double>& x) {
  return {std::pow(x[0] - 0.8, 2) + std::pow(x[1] - 0.7, 2), {x[0] + x[1] - 1.0}};
}

struct Combination {
  std::string global, local;
};

class KnownOptimum : public ::testing::TestWithParam<Combination> {};

TEST_P(KnownOptimum, IsFoundTo1e4) {
  study::OptimizerOptions o;
  o.global = GetParam().global;
  o.local = GetParam().local;
  o.global_evaluations = 600;
  // AUGLAG's subproblems take SBPLX more evaluations than COBYLA needs.
  o.local_evaluations = GetParam().local == "LN_SBPLX" ? 1200 : 400;
  o.xtol = 1e-9;
  const study::OptimizerResult r = study::minimize({0.1, 0.1}, 1, quadratic, o);
  ASSERT_TRUE(r.best.feasible) << r.best.violation;
  EXPECT_NEAR(r.best.x[0], 0.55, 1e-4);
  EXPECT_NEAR(r.best.x[1], 0.45, 1e-4);
  EXPECT_NEAR(r.best.value.objective, 0.125, 1e-4);
  EXPECT_LE(static_cast<int>(r.history.size()), 1 + 600 + o.local_evaluations);
  // The best is the best of the history: no feasible point the optimizer saw is better.
  for (const study::HistoryEntry& e : r.history) {
    if (e.feasible) {
      EXPECT_GE(e.value.objective, r.best.value.objective);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryAlgorithm, KnownOptimum,
    ::testing::Values(Combination{"GN_ISRES", "LN_COBYLA"}, Combination{"GN_ISRES", "LN_SBPLX"},
                      Combination{"GN_DIRECT_L", "LN_COBYLA"},
                      Combination{"GN_DIRECT_L", "LN_SBPLX"},
                      Combination{"GN_CRS2_LM", "LN_COBYLA"}, Combination{"GN_CRS2_LM", "LN_SBPLX"},
                      Combination{"none", "LN_COBYLA"}, Combination{"none", "LN_SBPLX"}),
    [](const auto& info) { return info.param.global + "_" + info.param.local; });

TEST(Minimize, GlobalStagesAloneReachTheOptimumRoughly) {
  for (const std::string global : {"GN_ISRES", "GN_DIRECT_L", "GN_CRS2_LM"}) {
    study::OptimizerOptions o;
    o.global = global;
    o.local = "none";
    o.global_evaluations = 2000;
    const study::OptimizerResult r = study::minimize({0.1, 0.1}, 1, quadratic, o);
    ASSERT_TRUE(r.best.feasible) << global;
    EXPECT_NEAR(r.best.value.objective, 0.125, 2e-2) << global;
    EXPECT_EQ(r.local_result, "");
  }
}

TEST(Minimize, KeepsItsBestWhenCobylaEndsOnAWorsePoint) {
  // Outside a circle, a tilted plane with a ripple; COBYLA cut at 6 evaluations ends on an
  // infeasible point although it saw a feasible one (found by a search over 300 random cases,
  // 14 of which did this with NLopt 2.7.1).
  const double cx = 0.93553907270468017, cy = 0.84631091834484062, r = 0.19398205392662399;
  const study::PointFunction f = [&](const std::vector<double>& x) {
    const double d2 = std::pow(x[0] - cx, 2) + std::pow(x[1] - cy, 2);
    return study::PointValue{
        0.098192651462945424 * x[0] - 0.22618842478426893 * x[1] + std::sin(5.0 * x[0]),
        {r * r - d2}};
  };
  study::OptimizerOptions o;
  o.global = "none";
  o.local_evaluations = 6;
  o.local_step = 0.14183088809979311;
  const study::OptimizerResult res =
      study::minimize({0.53441390721765059, 0.91396202255749781}, 1, f, o);
  const study::PointValue reported = f(res.reported_x);
  ASSERT_TRUE(res.best.feasible);
  EXPECT_GT(reported.constraints[0], o.tolerance) << "NLopt returned a feasible point here";
  for (const study::HistoryEntry& e : res.history) {
    if (e.feasible) {
      EXPECT_GE(e.value.objective, res.best.value.objective);
    }
  }
  EXPECT_EQ(f(res.best.x).objective, res.best.value.objective);
}

TEST(Minimize, NonFiniteValuesAndThrowsArePenaltiesNotNaN) {
  const study::PointFunction wild = [](const std::vector<double>& x) -> study::PointValue {
    if (x[0] > 0.7) throw std::runtime_error("diverged");
    if (x[0] > 0.5) return {std::nan(""), {std::nan("")}};
    return {std::pow(x[0] - 0.3, 2), {-1.0}};
  };
  study::OptimizerOptions o;
  o.global_evaluations = 100;
  o.local_evaluations = 50;
  const study::OptimizerResult r = study::minimize({0.9}, 1, wild, o);
  for (const study::HistoryEntry& e : r.history) {
    EXPECT_TRUE(std::isfinite(e.value.objective));
    EXPECT_TRUE(std::isfinite(e.value.constraints[0]));
  }
  EXPECT_TRUE(r.best.feasible);
  EXPECT_NEAR(r.best.x[0], 0.3, 1e-3);
}

TEST(Minimize, TheSameSeedGivesTheSameHistory) {
  study::OptimizerOptions o;
  o.global_evaluations = 80;
  o.local_evaluations = 20;
  o.seed = 7;
  const auto a = study::minimize({0.2, 0.9}, 1, quadratic, o);
  const auto b = study::minimize({0.2, 0.9}, 1, quadratic, o);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) EXPECT_EQ(a.history[i].x, b.history[i].x);
  o.seed = 8;
  const auto c = study::minimize({0.2, 0.9}, 1, quadratic, o);
  bool differs = c.history.size() != a.history.size();
  for (std::size_t i = 0; !differs && i < a.history.size(); ++i)
    differs = a.history[i].x != c.history[i].x;
  EXPECT_TRUE(differs) << "ISRES ignored its seed";
}

TEST(Minimize, AStopFlagEndsTheRunWithTheBestSoFar) {
  std::atomic<bool> stop{false};
  int calls = 0;
  const study::PointFunction counted = [&](const std::vector<double>& x) {
    if (++calls == 30) stop = true;
    return quadratic(x);
  };
  const study::OptimizerResult r = study::minimize({0.1, 0.1}, 1, counted, {}, {}, &stop);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.history.size(), 30u);
  EXPECT_EQ(calls, 30);
}

TEST(Minimize, ATimeLimitIsABudgetNotAStop) {
  const study::PointFunction slow = [](const std::vector<double>& x) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(2);
    while (std::chrono::steady_clock::now() < until) {
    }
    return quadratic(x);
  };
  study::OptimizerOptions o;
  o.global_evaluations = 100000;
  o.max_time = 0.05;
  const study::OptimizerResult r = study::minimize({0.1, 0.1}, 1, slow, o);
  EXPECT_TRUE(r.timed_out);
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(r.global_result, "MAXTIME_REACHED");
  EXPECT_LT(r.history.size(), 1000u);
}

TEST(Minimize, BadOptionsAreRefusedByName) {
  study::OptimizerOptions o;
  o.global = "GN_ISRESS";
  EXPECT_THAT(test::message_of([&] { study::validate(o); }),
              HasSubstr("global algorithm 'GN_ISRESS': NLopt has no such algorithm"));
  o.global = "GD_STOGO";
  EXPECT_THAT(test::message_of([&] { study::validate(o); }),
              HasSubstr("NLopt has it, but smc does not offer it"));
  o.global = "GN_ISRES";
  o.local = "LN_COBYLA ";
  EXPECT_THAT(test::message_of([&] { study::validate(o); }), HasSubstr("local algorithm"));
  o.local = "LN_COBYLA";
  o.global_evaluations = 0;
  EXPECT_THROW(study::validate(o), InvalidArgument);
}

}  // namespace
}  // namespace smc
