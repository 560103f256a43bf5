// `--set` as the tuner's variables and scenarios use it: elements of arrays (key[i], key[i][j])
// and keys inside arrays of tables (tune.variables[1].max), each refused by name when absent.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/compose/config.h>

#include "support/expect.h"

namespace smc {
namespace {
namespace config_edit_test {

using ::testing::HasSubstr;

compose::Config sample() {
  return compose::Config::from_string(R"(
[reaching]
lambda = [-3.0, -2.0]
[surface]
Q = [[1.0, 0.0], [0.0, 1.0]]
[[tune.variables]]
key = "reaching.rho"
max = 20
[[tune.variables]]
key = "smoothing.delta"
max = 2
)",
                                      "<test>", ".");
}

double at(const compose::Config& c, const std::string& path) {
  return toml::at_path(c.root(), path).value<double>().value();
}

TEST(ConfigEdit, SetsElementsOfArraysAndKeysInArraysOfTables) {
  compose::Config c = sample();
  c.apply_override("reaching.lambda[1]=-7.5");
  c.apply_override("surface.Q[1][0]=0.25");
  c.apply_override("tune.variables[1].max=3.5");
  EXPECT_EQ(at(c, "reaching.lambda[0]"), -3.0);
  EXPECT_EQ(at(c, "reaching.lambda[1]"), -7.5);
  EXPECT_EQ(at(c, "surface.Q[1][0]"), 0.25);
  EXPECT_EQ(at(c, "surface.Q[0][0]"), 1.0);
  EXPECT_EQ(at(c, "tune.variables[1].max"), 3.5);
  EXPECT_EQ(at(c, "tune.variables[0].max"), 20.0);
  EXPECT_EQ(c.overrides().count("tune.variables[1].max"), 1u);
}

TEST(ConfigEdit, AnElementThatIsNotThereIsRefusedByName) {
  const auto refused = [](const std::string& assignment) {
    compose::Config c = sample();
    return test::message_of([&] { c.apply_override(assignment); });
  };
  EXPECT_THAT(refused("reaching.lambda[2]=1"),
              HasSubstr("index 2 is past the end of reaching.lambda"));
  EXPECT_THAT(refused("reaching.rho[0]=1"),
              HasSubstr("'reaching.rho' is not in the configuration"));
  EXPECT_THAT(refused("surface.Q[0][0][0]=1"), HasSubstr("not an array"));
  EXPECT_THAT(refused("surface.Q[0]=1"), HasSubstr("is itself an array"));
  EXPECT_THAT(refused("tune.variables[2].max=1"),
              HasSubstr("'variables[2]' does not exist (2 entries, from 0)"));
  EXPECT_THAT(refused("reaching.lambda[x]=1"), HasSubstr("is not name[index]"));
  EXPECT_THAT(refused("reaching.lambda[0].x=1"), HasSubstr("is not a table"));
}

}  // namespace config_edit_test
}  // namespace
}  // namespace smc
