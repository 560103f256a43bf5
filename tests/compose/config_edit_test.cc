// config_edit.cc: Config::apply_override, Config::set and Config::remove_key (`--set`,
// `--unset`), as config.h states them. Elements of arrays (key[i]) are tests/study's
// config_edit_test.cc.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/compose/config.h>

#include "support/expect.h"

namespace smc {
namespace {
namespace compose_config_edit_test {

using ::testing::HasSubstr;

const char* const kText = R"(
[reaching]
rho = 10.0
lambda = [-3.0, -2.0]
[plant]
plugin = "aircraft_longitudinal"
)";

compose::Config sample() {
  return compose::Config::from_string(kText, "<test>", ".");
}

const toml::node* at(const compose::Config& c, const std::string& path) {
  return toml::at_path(c.root(), path).node();
}

TEST(ComposeConfigEdit, AnOverrideIsReadAsTomlAndRecorded) {
  compose::Config c = sample();
  c.apply_override("reaching.rho=5");
  c.apply_override("reaching.lambda=[-1.5, -2.5]");
  c.apply_override("smoothing.on=true");
  c.apply_override("plant.plugin=\"linear\"");
  EXPECT_EQ(at(c, "reaching.rho")->value<double>(), 5.0);
  EXPECT_EQ(at(c, "reaching.lambda[1]")->value<double>(), -2.5);
  EXPECT_EQ(at(c, "smoothing.on")->value<bool>(), true);
  EXPECT_EQ(at(c, "plant.plugin")->value<std::string>(), "linear");
  for (const char* key : {"reaching.rho", "reaching.lambda", "smoothing.on", "plant.plugin"}) {
    ASSERT_EQ(c.overrides().count(key), 1u) << key;
    EXPECT_THAT(c.overrides().at(key), HasSubstr("--set " + std::string(key) + "="));
  }
  // TOML values are not "given" text.
  EXPECT_TRUE(c.given().empty());
}

TEST(ComposeConfigEdit, TextThatIsNotTomlIsABareStringAndWhatWasGivenIsKept) {
  compose::Config c = sample();
  c.apply_override("plant.plugin=linear");
  EXPECT_EQ(at(c, "plant.plugin")->value<std::string>(), "linear");
  ASSERT_EQ(c.given().count("plant.plugin"), 1u);
  EXPECT_THAT(c.given().at("plant.plugin"), HasSubstr("linear"));
  c.apply_override("reaching.rho=");
  ASSERT_EQ(c.given().count("reaching.rho"), 1u);
  EXPECT_THAT(c.given().at("reaching.rho"), HasSubstr("nothing"));
  // A later TOML value of the same key forgets what was given.
  c.apply_override("reaching.rho=4");
  EXPECT_EQ(c.given().count("reaching.rho"), 0u);
}

TEST(ComposeConfigEdit, AMalformedAssignmentIsRefused) {
  for (const char* bad : {"reaching.rho", "=5", "reaching..rho=5"}) {
    compose::Config c = sample();
    const std::string message = test::message_of([&] { c.apply_override(bad); });
    EXPECT_THAT(message, HasSubstr(bad)) << bad;
    EXPECT_NE(message, "(no exception)") << bad;
  }
}

TEST(ComposeConfigEdit, APathThroughANonTableIsRefusedNamingIt) {
  compose::Config c = sample();
  const std::string message = test::message_of([&] { c.apply_override("reaching.rho.x=1"); });
  EXPECT_THAT(message, HasSubstr("--set reaching.rho.x=1"));
  EXPECT_THAT(message, HasSubstr("'rho' is not a table"));
  EXPECT_EQ(at(c, "reaching.rho")->value<double>(), 10.0);  // Untouched.
}

TEST(ComposeConfigEdit, SetNamesItsSourceInLaterErrors) {
  compose::Config c = sample();
  c.set("reaching.rho", toml::value<double>(7.0), "tune.scenarios[1]");
  EXPECT_EQ(at(c, "reaching.rho")->value<double>(), 7.0);
  const compose::Section reaching = c.top().table("reaching");
  EXPECT_EQ(reaching.location("rho").source, "tune.scenarios[1]");
  EXPECT_THAT(std::string(reaching.error("rho", "too large").what()),
              HasSubstr("tune.scenarios[1]: reaching.rho: too large"));
}

TEST(ComposeConfigEdit, RemoveKeyDropsTheKeyAndRecordsTheUnset) {
  compose::Config c = sample();
  c.remove_key("reaching.lambda");
  EXPECT_EQ(at(c, "reaching.lambda"), nullptr);
  EXPECT_NE(at(c, "reaching.rho"), nullptr);
  ASSERT_EQ(c.overrides().count("reaching.lambda"), 1u);
  EXPECT_EQ(c.overrides().at("reaching.lambda"), "--unset reaching.lambda");
}

TEST(ComposeConfigEdit, RemovingAMissingKeyNamesTheNearest) {
  compose::Config c = sample();
  const std::string message = test::message_of([&] { c.remove_key("reaching.lamda"); });
  EXPECT_THAT(message, HasSubstr("--unset reaching.lamda"));
  EXPECT_THAT(message, HasSubstr("no key 'reaching.lamda'"));
  EXPECT_THAT(message, HasSubstr("reaching.lambda"));
  EXPECT_THROW(c.remove_key("nothing.here"), UnknownKeyError);
}

TEST(ComposeConfigEdit, TheTextIsThatParsedBeforeAnyEdit) {
  compose::Config c = sample();
  c.apply_override("reaching.rho=5");
  c.remove_key("plant.plugin");
  ASSERT_NE(c.text(), nullptr);
  EXPECT_EQ(*c.text(), kText);
  // The edited document itself says rho = 5 and has no plugin.
  const compose::Config reread = compose::Config::from_string(c.toml_text(), "<again>", ".");
  EXPECT_EQ(at(reread, "reaching.rho")->value<double>(), 5.0);
  EXPECT_EQ(at(reread, "plant.plugin"), nullptr);
}

}  // namespace compose_config_edit_test
}  // namespace
}  // namespace smc
