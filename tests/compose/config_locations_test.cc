// config_locations.cc: Section::location, Section::error (which follows a value to the `--set`
// that gave it), Section::describe, key_named_in and overridden, as config.h states them.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/compose/config.h>

#include "support/toml_at.h"

namespace smc {
namespace {
namespace compose_config_locations_test {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kText = R"(
[simulation]
t_final = 15.0
dt = 0.004
[reaching]
lambda = [-3.0, -2.0]
k = 1.0
c = 2.0
)";

compose::Config sample() {
  return compose::Config::from_string(kText, "<test>", ".");
}

TEST(ComposeConfigLocations, AKeyOfTheFileIsAtItsLineAndColumn) {
  const compose::Config c = sample();
  const compose::Section s = c.top().table("simulation");
  EXPECT_EQ(s.location("t_final").str(), test::toml_at(kText, "t_final", "15.0"));
  EXPECT_EQ(s.location("dt").str(), test::toml_at(kText, "dt =", "0.004"));
}

TEST(ComposeConfigLocations, AnErrorIsLocationThenDottedKeyThenMessage) {
  const compose::Config c = sample();
  const compose::Section s = c.top().table("simulation");
  EXPECT_EQ(std::string(s.error("dt", "must be positive").what()),
            test::toml_at(kText, "dt =", "0.004") + ": simulation.dt: must be positive");
  EXPECT_EQ(s.dotted("dt"), "simulation.dt");
}

TEST(ComposeConfigLocations, ASectionErrorIsAtItsTable) {
  const compose::Config c = sample();
  const compose::Section s = c.top().table("reaching");
  EXPECT_EQ(std::string(s.error("give a law").what()),
            test::toml_at(kText, "[reaching]", "[reaching]") + ": [reaching]: give a law");
}

TEST(ComposeConfigLocations, AKeyASetGaveIsAtThatSet) {
  compose::Config c = sample();
  c.apply_override("simulation.dt=0.0007");
  const compose::Section s = c.top().table("simulation");
  EXPECT_EQ(s.location("dt").str(), "--set simulation.dt=0.0007");
  EXPECT_TRUE(s.overridden("dt"));
  EXPECT_FALSE(s.overridden("t_final"));
  // A check of t_final that names the dt the user just changed points at that --set.
  EXPECT_THAT(std::string(s.error("t_final", "is not a multiple of dt = 0.0007").what()),
              StartsWith("--set simulation.dt=0.0007: simulation.t_final:"));
  // One that does not name it stays at t_final's own line.
  EXPECT_THAT(std::string(s.error("t_final", "is too long").what()),
              StartsWith(test::toml_at(kText, "t_final", "15.0") + ":"));
}

TEST(ComposeConfigLocations, AnElementSetMakesTheWholeKeyOverridden) {
  compose::Config c = sample();
  c.apply_override("reaching.lambda[1]=-7");
  const compose::Section s = c.top().table("reaching");
  EXPECT_TRUE(s.overridden("lambda"));
  EXPECT_EQ(s.location("lambda").str(), "--set reaching.lambda[1]=-7");
}

TEST(ComposeConfigLocations, DescribeSaysWhatASetGaveThatWasNotToml) {
  compose::Config c = sample();
  c.apply_override("reaching.k=abc");
  const compose::Section s = c.top().table("reaching");
  EXPECT_THAT(s.describe("k"), HasSubstr("the word 'abc'"));
  EXPECT_THAT(s.describe("c"), HasSubstr("2"));
  EXPECT_THROW((void)s.describe("absent"), ConfigError);
}

TEST(ComposeConfigLocations, KeyNamedInFindsTheEarliestWholeWord) {
  const compose::Config c = sample();
  const compose::Section reaching = c.top().table("reaching");
  EXPECT_EQ(reaching.key_named_in("k and c must be >= 0"), std::optional<std::string>("k"));
  EXPECT_EQ(reaching.key_named_in("c must exceed k"), std::optional<std::string>("c"));
  EXPECT_EQ(reaching.key_named_in("the lambdas are bad"), std::nullopt);  // Not a whole word.
  const compose::Section sim = c.top().table("simulation");
  EXPECT_EQ(sim.key_named_in("the width is wrong"), std::nullopt);  // "dt" inside "width".
}

TEST(ComposeConfigLocations, AnAbsentKeyIsAtItsSectionAndAnAbsentSectionAtTheSource) {
  const compose::Config c = sample();
  EXPECT_EQ(c.top().table("reaching").location("rho").str(),
            test::toml_at(kText, "[reaching]", "[reaching]"));
  EXPECT_EQ(c.top().table("nothing").location("x").str(), "<test>");
}

}  // namespace compose_config_locations_test
}  // namespace
}  // namespace smc
