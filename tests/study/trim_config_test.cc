// The trim reader of `smc trim` (compose::prepare_trim) on the maglev plugin: each condition
// titled as asked for, and a [plant.trim] key that is neither a state nor an input refused at
// its line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/compose/trim_config.h>
#include <string>

#include "support/expect.h"
#include "support/real_plugins.h"

namespace smc {
namespace {
namespace trim_config_test {

using ::testing::HasSubstr;
using ::testing::StartsWith;

compose::TrimJob trimmed(const std::string& toml) {
  return compose::prepare_trim(compose::Config::from_string(toml, "<trim>", "."),
                               test::real_plugins());
}

TEST(TrimConfig, EachConditionIsTitledAsAskedFor) {
  const compose::TrimJob job = trimmed(
      "[plant]\nplugin = \"maglev\"\n[plant.trim]\ngap = 0.012\n"
      "[schedule]\nvariable = \"gap\"\npoints = [{ gap = 0.01 }, { gap = 0.014 }]\n");
  ASSERT_EQ(job.conditions.size(), 3u);
  EXPECT_EQ(job.conditions[0].title, "[plant.trim]");
  EXPECT_EQ(job.conditions[1].title, "[schedule] point 1");
  EXPECT_EQ(job.conditions[2].title, "[schedule] point 2");
  EXPECT_EQ(job.conditions[2].point.point.x(0), 0.014);
}

TEST(TrimConfig, ATrimKeyThatIsNoStateNorInputIsRefusedAtItsLine) {
  const std::string what = test::message_of(
      [] { (void)trimmed("[plant]\nplugin = \"maglev\"\n[plant.trim]\ngapp = 0.012\n"); });
  EXPECT_EQ(what,
            "<trim>:4:8: unknown key 'gapp' in [plant.trim] (did you mean 'gap'?); valid keys: "
            "gap, velocity, current, start");
  EXPECT_THROW((void)trimmed("[plant]\nplugin = \"maglev\"\n[plant.trim]\ngapp = 0.012\n"),
               UnknownKeyError);
}

TEST(TrimConfig, NothingToTrimAndNoPlantAreRefused) {
  EXPECT_THAT(test::message_of([] { (void)trimmed("[plant]\nplugin = \"maglev\"\n"); }),
              HasSubstr("<trim>: nothing to trim: add [plant.trim]"));
  EXPECT_THAT(test::message_of([] { (void)trimmed("title = \"x\"\n"); }),
              StartsWith("<trim>: missing [plant]"));
}

}  // namespace trim_config_test
}  // namespace
}  // namespace smc
