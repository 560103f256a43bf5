// montecarlo_config.cc: [montecarlo] read into sampled keys and a sampling plan
// (read_montecarlo), as montecarlo_config.h states it.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/compose/montecarlo_config.h>

#include "support/expect.h"
#include "support/toml_at.h"

namespace smc {
namespace {
namespace compose_montecarlo_config_test {

using study::DistributionKind;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::string kText = R"(
[montecarlo]
samples = 200
seed = 7
sampling = "latin_hypercube"
metrics = ["reaching_time", "tracking.h.iae"]
rank_by = "tracking.h.iae"
worst = 3
correlation = [[1.0, 0.5, 0.0], [0.5, 1.0, 0.0], [0.0, 0.0, 1.0]]
[[montecarlo.parameters]]
keys = ["plant.params.d_Mq", "plant.params.d_MdE"]
distribution = "uniform"
min = -0.2
max = 0.3
[[montecarlo.parameters]]
key = "reaching.rho"
distribution = "truncated_normal"
mean = 10.0
std = 2.0
min = 5.0
max = 15.0
)";

compose::Config sample(const std::string& text) {
  return compose::Config::from_string(text, "<test>", ".");
}

std::string refusal(const std::string& text) {
  return test::message_of(
      [&] { (void)compose::read_montecarlo(sample(text), std::nullopt, std::nullopt); });
}

// A one-parameter [montecarlo] with `extra` lines in [montecarlo] and `fields` in the parameter.
std::string one(const std::string& extra, const std::string& fields = "min = 0.0\nmax = 1.0\n",
                const std::string& distribution = "uniform") {
  return "[montecarlo]\n" + extra + "[[montecarlo.parameters]]\nkey = \"reaching.rho\"\n" +
         "distribution = \"" + distribution + "\"\n" + fields;
}

TEST(ComposeMonteCarloConfig, TheSetupIsTheValuesOfTheText) {
  const compose::MonteCarloSetup s =
      compose::read_montecarlo(sample(kText), std::nullopt, std::nullopt);
  ASSERT_EQ(s.parameters.size(), 3u);
  // A plant parameter is sampled on the truth (the design is nominal by default).
  EXPECT_EQ(s.parameters[0].key, "plant.truth.d_Mq");
  EXPECT_EQ(s.parameters[1].key, "plant.truth.d_MdE");
  EXPECT_EQ(s.parameters[2].key, "reaching.rho");
  EXPECT_EQ(s.parameters[0].where, "montecarlo.parameters[0]");
  EXPECT_EQ(s.parameters[2].where, "montecarlo.parameters[1]");
  for (int i : {0, 1}) {
    EXPECT_EQ(s.parameters[i].distribution.kind, DistributionKind::kUniform);
    EXPECT_EQ(s.parameters[i].distribution.min, -0.2);
    EXPECT_EQ(s.parameters[i].distribution.max, 0.3);
  }
  const study::Distribution& rho = s.parameters[2].distribution;
  EXPECT_EQ(rho.kind, DistributionKind::kTruncatedNormal);
  EXPECT_EQ(rho.mean, 10.0);
  EXPECT_EQ(rho.std, 2.0);
  EXPECT_EQ(rho.min, 5.0);
  EXPECT_EQ(rho.max, 15.0);
  EXPECT_EQ(s.plan.samples, 200u);
  EXPECT_EQ(s.plan.seed, 7u);
  EXPECT_TRUE(s.plan.latin_hypercube);
  ASSERT_EQ(s.plan.parameters.size(), 3u);
  EXPECT_EQ(s.plan.correlation(0, 1), 0.5);
  EXPECT_EQ(s.plan.correlation(2, 2), 1.0);
  EXPECT_THAT(s.metrics, ElementsAre("reaching_time", "tracking.h.iae"));
  EXPECT_EQ(s.rank_by, "tracking.h.iae");
  EXPECT_EQ(s.worst, 3u);
  EXPECT_EQ(s.design, compose::StudyDesign::kNominal);
}

TEST(ComposeMonteCarloConfig, TheCommandLinesSamplesAndSeedReplaceTheFiles) {
  const compose::MonteCarloSetup s = compose::read_montecarlo(sample(kText), 17, 99);
  EXPECT_EQ(s.plan.samples, 17u);
  EXPECT_EQ(s.plan.seed, 99u);
  EXPECT_THAT(test::message_of([&] { (void)compose::read_montecarlo(sample(kText), 0, 1); }),
              HasSubstr("--samples"));
}

TEST(ComposeMonteCarloConfig, DefaultsAndRedesign) {
  const compose::MonteCarloSetup s = compose::read_montecarlo(
      sample("[montecarlo]\nredesign = true\n[[montecarlo.parameters]]\n"
             "key = \"plant.params.x\"\ndistribution = \"normal\"\nmean = 1.0\nstd = 0.5\n"),
      std::nullopt, std::nullopt);
  EXPECT_EQ(s.design, compose::StudyDesign::kRedesigned);
  EXPECT_EQ(s.parameters.at(0).key, "plant.params.x");  // Redesigned: the nominal key.
  EXPECT_EQ(s.plan.samples, 1000u);
  EXPECT_EQ(s.plan.seed, 1u);
  EXPECT_FALSE(s.plan.latin_hypercube);
  EXPECT_EQ(s.plan.correlation.size(), 0);
  EXPECT_EQ(s.worst, 10u);
  EXPECT_TRUE(s.metrics.empty());
}

TEST(ComposeMonteCarloConfig, EachBadInputIsRefusedAtItsKey) {
  EXPECT_THAT(refusal("[plant]\nplugin = \"linear\"\n"), HasSubstr("no [montecarlo] section"));
  EXPECT_THAT(refusal("[montecarlo]\nsamples = 10\n"), HasSubstr("montecarlo.parameters"));
  const std::string located[][3] = {
      {"samples = 0\n", "samples", "0"},
      {"samples = 2.5\n", "samples", "2.5"},
      {"samples = 2000000000\n", "samples", "2000000000"},
      {"seed = -1\n", "seed", "-1"},
      {"sampling = \"sobol\"\n", "sampling", "\"sobol\""},
      {"worst = 1001\n", "worst", "1001"},
      {"correlation = [[1.0, 0.0], [0.0, 1.0]]\n", "correlation", "[["},
  };
  for (const auto& [line, key, value] : located) {
    const std::string text = one(line);
    EXPECT_THAT(refusal(text),
                HasSubstr(test::toml_at(text, key + " =", value) + ": montecarlo." + key + ":"))
        << line;
  }
  const std::string bad_kind = one("", "min = 0.0\nmax = 1.0\n", "uniformm");
  EXPECT_THAT(refusal(bad_kind), HasSubstr(test::toml_at(bad_kind, "distribution", "\"uniformm\"") +
                                           ": montecarlo.parameters[0].distribution"));
  const std::string unknown_field = one("", "min = 0.0\nmax = 1.0\nmean = 3.0\n");
  EXPECT_THAT(refusal(unknown_field),
              HasSubstr(test::toml_at(unknown_field, "mean", "3.0") +
                        ": unknown key 'mean' in [montecarlo.parameters[0]]"));
  EXPECT_THAT(refusal(one("", "min = 2.0\nmax = 1.0\n")), HasSubstr("[montecarlo.parameters[0]]"));
  EXPECT_THAT(refusal(one("", "mean = 0.0\nstd = -1.0\n", "normal")),
              HasSubstr("[montecarlo.parameters[0]]"));
  EXPECT_THAT(refusal(one("unknown = 1\n")),
              HasSubstr(test::toml_at(one("unknown = 1\n"), "unknown", "1") +
                        ": unknown key 'unknown' in [montecarlo]"));
  EXPECT_THAT(refusal(one("correlation = [[1.0]]\n") +
                      "[[montecarlo.parameters]]\nkey = \"reaching.rho\"\n"
                      "distribution = \"uniform\"\nmin = 0.0\nmax = 1.0\n"),
              HasSubstr("'reaching.rho' is sampled twice (also by montecarlo.parameters[0])"));
}

TEST(ComposeMonteCarloConfig, ACorrelationThatIsNotOneIsRefused) {
  const std::string text =
      "[montecarlo]\ncorrelation = [[1.0, 2.0], [2.0, 1.0]]\n[[montecarlo.parameters]]\n"
      "keys = [\"a.x\", \"a.y\"]\ndistribution = \"uniform\"\nmin = 0.0\nmax = 1.0\n";
  EXPECT_THAT(refusal(text), HasSubstr("[montecarlo]"));
  EXPECT_NO_THROW((void)compose::read_montecarlo(
      sample("[montecarlo]\ncorrelation = [[1.0, 0.2], [0.2, 1.0]]\n" +
             text.substr(text.find("[[montecarlo.parameters]]"))),
      std::nullopt, std::nullopt));
}

TEST(ComposeMonteCarloConfig, KeyAndKeysAreExclusive) {
  const std::string both = one("", "min = 0.0\nmax = 1.0\nkeys = [\"a.b\"]\n");
  EXPECT_THAT(refusal(both), HasSubstr("[montecarlo.parameters[0]]: give the sampled key"));
}

}  // namespace compose_montecarlo_config_test
}  // namespace
}  // namespace smc
