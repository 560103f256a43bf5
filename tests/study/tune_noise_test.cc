// The tuner under measurement noise, on the linear plant plugin (a double integrator with a
// noisy position sensor and a disturbance to reject): a tuning on several realizations holds
// up on fresh noise where a tuning on one overfits it, the validation table counts what plain
// simulations of its seeds give, and what binds is what the margins say.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/metric_paths.h>
#include <smc/core/verdict.h>
#include <cmath>
#include <iostream>
#include <set>

#include <smc/compose/config.h>
#include <smc/compose/simulate_config.h>
#include <smc/compose/tune_run.h>
#include <smc/compose/tune_scenarios.h>
#include <smc/report/tune_checks.h>
#include <smc/report/tune_files.h>
#include <smc/report/tune_report.h>
#include <smc/report/tuned_toml.h>

#include "support/noisy_double_integrator.h"
#include "support/real_plugins.h"

namespace smc {
namespace {
namespace tune_noise_test {

using test::kBound;
using test::tuning;
using ::testing::HasSubstr;

compose::TuneJob job(const std::string& text) {
  return compose::prepare_tune(compose::Config::from_string(text, "<test>", SMC_PROJECT_DIR),
                               test::real_plugins());
}

double pass_rate(const study::TuneResult& r) {
  const study::ScenarioValidation& v = r.validation->scenarios.at(0);
  return static_cast<double>(v.passed) / static_cast<double>(v.flights);
}

TEST(TuneNoise, EightRealizationsPassMoreFreshSeedsThanOne) {
  const compose::TuneJob one = job(tuning(1, 50));
  const compose::TuneJob eight = job(tuning(8, 50));
  const study::TuneResult r1 = compose::run_tune(one);
  const study::TuneResult r8 = compose::run_tune(eight);
  ASSERT_TRUE(r1.best.feasible);
  ASSERT_TRUE(r8.best.feasible);
  ASSERT_TRUE(r1.validation && r8.validation);
  ASSERT_EQ(r1.validation->scenarios.at(0).flights, 50U);
  ASSERT_EQ(r8.validation->scenarios.at(0).flights, 50U);
  const double p1 = pass_rate(r1), p8 = pass_rate(r8);
  std::cout << "fresh seeds passed: tuned on 1 realization " << p1 * 50 << " of 50 (lambda "
            << r1.best.values[0] << "), on 8: " << p8 * 50 << " of 50 (lambda " << r8.best.values[0]
            << ")\n";
  ::testing::Test::RecordProperty("pass_rate_1", std::to_string(p1));
  ::testing::Test::RecordProperty("pass_rate_8", std::to_string(p8));
  EXPECT_LT(p1, report::kValidationPassRate);  // The problem overfits one realization...
  EXPECT_GT(p8, p1);                           // ...and eight do better.
  // The warning says so, in the words of the manual.
  bool warned = false;
  for (const std::string& w : report::tuning_warnings(one, r1)) {
    warned = warned ||
             w.find("tuned on 1 realization, passes 'nominal' on " +
                    std::to_string(r1.validation->scenarios[0].passed) +
                    " of 50 fresh ones: overfit; raise noise_realizations") != std::string::npos;
  }
  EXPECT_TRUE(warned);
}

// The 95% Wilson score interval, from its formula.
std::pair<double, double> wilson(double k, double n) {
  const double z = 1.959963984540054, p = k / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

TEST(TuneNoise, TheValidationTableCountsWhatPlainSimulationsOfItsSeedsGive) {
  const compose::TuneJob j = job(tuning(2, 12));
  const study::TuneResult r = compose::run_tune(j);
  ASSERT_TRUE(r.best.feasible);
  const nlohmann::json json = report::tuning_json(j, r);
  const MetricBound bound = parse_bound(kBound);
  // The scenario's configuration with the tuned gain and a seed, flown as smc simulate would.
  const auto fly = [&](std::int64_t seed) {
    compose::Config c = j.scenarios->config_at(0, r.best.values);
    c.set("simulation.noise.seed", toml::value<std::int64_t>(seed), "test");
    const compose::SimulationJob s = compose::prepare_simulation(c, test::real_plugins());
    return *metric_value(compose::run_simulation(s).metrics, bound.path);
  };
  // Tuned on the two seeds the JSON lists: each realization's margin, bit for bit.
  const nlohmann::json& tuned_seeds = json["noise"]["seeds"]["nominal"];
  ASSERT_EQ(tuned_seeds.size(), 2U);
  // Realization 0: the scenario's seed as before realizations, derived from tune.seed (1).
  EXPECT_EQ(tuned_seeds[0].get<std::int64_t>(), compose::noise_seed(1, 0));
  for (std::size_t i = 0; i < 2; ++i) {
    const double m = (fly(tuned_seeds[i].get<std::int64_t>()) - bound.value) / bound.value;
    EXPECT_EQ(json["best"]["scenarios"][0]["realizations"][i]["margins"][kBound].get<double>(), m)
        << i;
  }
  // Validated on twelve others: the passes counted here, and their interval.
  const nlohmann::json& v = json["validation"]["scenarios"][0];
  ASSERT_EQ(v["noise_seeds"].size(), 12U);
  std::set<std::int64_t> seeds;
  std::size_t passed = 0;
  for (const nlohmann::json& s : v["noise_seeds"]) {
    seeds.insert(s.get<std::int64_t>());
    passed += fly(s.get<std::int64_t>()) <= bound.value ? 1 : 0;
  }
  EXPECT_EQ(seeds.size(), 12U);
  for (const nlohmann::json& s : tuned_seeds) EXPECT_EQ(seeds.count(s.get<std::int64_t>()), 0U);
  EXPECT_EQ(v["passed"].get<std::size_t>(), passed);
  EXPECT_EQ(v["constraints"][kBound]["passed"].get<std::size_t>(), passed);
  EXPECT_EQ(v["constraints"]["completed"]["passed"].get<std::size_t>(), 12U);
  const auto [low, high] = wilson(static_cast<double>(passed), 12.0);
  EXPECT_NEAR(v["wilson_95"][0].get<double>(), low, 1e-12);
  EXPECT_NEAR(v["wilson_95"][1].get<double>(), high, 1e-12);
  const std::string report = report::tuning_report(j, r);
  EXPECT_THAT(report, HasSubstr("## Validation on fresh noise"));
  EXPECT_THAT(report, HasSubstr("| nominal | 12 fresh | " + std::to_string(passed) + "/12 = "));
  EXPECT_EQ(report.find("overfit") != std::string::npos, passed < 0.95 * 12) << report;
}

TEST(TuneNoise, WhatBindsIsTheLeastMarginComputedFromTheValues) {
  const compose::TuneJob j = job(tuning(3, 0));
  const study::TuneResult r = compose::run_tune(j);
  ASSERT_TRUE(r.best.feasible);
  EXPECT_FALSE(r.validation.has_value());  // validation_realizations = 0.
  const nlohmann::json json = report::tuning_json(j, r);
  EXPECT_TRUE(json["validation"].is_null());
  // The worst realization's final error, from the three realizations' margins.
  double worst = -1.0;
  for (const nlohmann::json& f : json["best"]["scenarios"][0]["realizations"]) {
    worst = std::max(worst, f["margins"][kBound].get<double>());
  }
  const double value = json["best"]["scenarios"][0]["constraints"][kBound]["value"].get<double>();
  EXPECT_EQ((value - 0.05) / 0.05, worst);
  if (worst < -0.01) {
    EXPECT_TRUE(json["binding"].is_null()) << json["binding"].dump();
  } else {
    EXPECT_EQ(json["binding"]["constraint"], kBound);
    EXPECT_EQ(json["binding"]["scenario"], "nominal");
    EXPECT_EQ(json["binding"]["margin"].get<double>(), worst);
  }
  // The same tuning with a bound five times looser: the gain goes to its bound with slack.
  std::string loose = tuning(1, 0);
  loose.replace(loose.find("<= 0.05"), 7, "<= 0.25");
  const compose::TuneJob jl = job(loose);
  const study::TuneResult rl = compose::run_tune(jl);
  ASSERT_TRUE(rl.best.feasible);
  const nlohmann::json jsonl = report::tuning_json(jl, rl);
  const double m =
      (jsonl["best"]["scenarios"][0]["constraints"]["tracking.x.max_abs_final <= 0.25"]["value"]
           .get<double>() -
       0.25) /
      0.25;
  ASSERT_LT(m, -0.01);
  EXPECT_TRUE(jsonl["binding"].is_null()) << jsonl["binding"].dump();
  EXPECT_THAT(report::tuning_report(jl, rl), HasSubstr("Nothing binds"));
}

TEST(TuneNoise, TheCliffFlagsAreTheFlipsOfIndependentFlightsAtEachNeighbour) {
  const compose::TuneJob j = job(tuning(2, 0));
  const study::TuneResult r = compose::run_tune(j);
  ASSERT_TRUE(r.best.feasible);
  const nlohmann::json json = report::tuning_json(j, r);
  const MetricBound bound = parse_bound(kBound);
  const nlohmann::json& seeds = json["noise"]["seeds"]["nominal"];
  // The worst margin over the two realizations tuned on, at lambda = `value`.
  const auto worst_margin = [&](double value) {
    double worst = -1e300;
    for (const nlohmann::json& seed : seeds) {
      compose::Config c = j.scenarios->config_at(0, {value});
      c.set("simulation.noise.seed", toml::value<std::int64_t>(seed.get<std::int64_t>()), "test");
      const compose::SimulationJob s = compose::prepare_simulation(c, test::real_plugins());
      const double m = *metric_value(compose::run_simulation(s).metrics, bound.path);
      worst = std::max(worst, (m - bound.value) / bound.value);
    }
    return worst;
  };
  const double lambda = r.best.values[0];
  const double at = worst_margin(lambda);
  ASSERT_LE(at, 1e-6);
  // The neighbours of the manual's rule: ±5% of the value, ±1% of the range [-40, -0.5].
  const std::vector<double> expected{lambda + 0.05 * std::abs(lambda),
                                     lambda - 0.05 * std::abs(lambda), lambda + 0.395,
                                     lambda - 0.395};
  const nlohmann::json& cliffs = json["cliffs"];
  ASSERT_EQ(cliffs["neighbours"].size(), expected.size());
  std::vector<double> flips;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(cliffs["neighbours"][i]["to"].get<double>(), expected[i], 1e-12) << i;
    const double there = worst_margin(cliffs["neighbours"][i]["to"].get<double>());
    if (there > 1e-6) flips.push_back(cliffs["neighbours"][i]["to"].get<double>());
  }
  ASSERT_EQ(cliffs["flips"].size(), flips.size());
  for (std::size_t i = 0; i < flips.size(); ++i) {
    EXPECT_EQ(cliffs["flips"][i]["to"].get<double>(), flips[i]);
    EXPECT_EQ(cliffs["flips"][i]["constraint"], kBound);
  }
  // The bound is active at the optimum: a slower gain misses it, so something flips.
  EXPECT_FALSE(flips.empty());
}

TEST(TuneNoise, ABadRealizationCountIsRefusedWithItsRange) {
  const std::string base = test::tuning(2, 5);
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, std::string>>{{"noise_realizations", "0"},
                                                        {"noise_realizations", "2.5"},
                                                        {"noise_realizations", "20000"},
                                                        {"validation_realizations", "-1"},
                                                        {"validation_realizations", "1e9"}}) {
    compose::Config c = compose::Config::from_string(base, "tune.toml", SMC_PROJECT_DIR);
    c.apply_override("tune." + key + "=" + value);
    try {
      (void)compose::prepare_tune(c, test::real_plugins(), std::nullopt, 1);
      ADD_FAILURE() << key << " = " << value << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr("tune." + key));
      EXPECT_THAT(e.what(), HasSubstr(key == "noise_realizations" ? "[1, 10000]" : "[0, 10000]"));
    }
  }
}

TEST(TuneNoise, WithoutNoiseRealizationsAreRefusedAndValidationIsOneDeterministicFlight) {
  try {
    (void)job(tuning(4, 20, false));
    ADD_FAILURE() << "noise_realizations = 4 without noise was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("noise_realizations = 4"));
    EXPECT_THAT(e.what(), HasSubstr("[simulation.noise]"));
  }
  const compose::TuneJob j = job(tuning(1, 20, false));
  const study::TuneResult r = compose::run_tune(j);
  ASSERT_TRUE(r.validation);
  const study::ScenarioValidation& v = r.validation->scenarios.at(0);
  EXPECT_FALSE(v.noisy);
  EXPECT_EQ(v.flights, 1U);
  const nlohmann::json json = report::tuning_json(j, r);
  EXPECT_FALSE(json["validation"]["scenarios"][0]["noise"].get<bool>());
  EXPECT_TRUE(json["noise"]["seeds"]["nominal"].is_null());
  EXPECT_THAT(report::tuning_report(j, r), HasSubstr("| nominal | 1, no noise | "));
}

}  // namespace tune_noise_test
}  // namespace
}  // namespace smc
