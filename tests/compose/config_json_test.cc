// config_json.cc: a configuration read and edited through JSON values (config_json.h, and
// Config::from_json of config.h).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/compose/config_json.h>

#include "support/expect.h"

namespace smc {
namespace {
namespace compose_config_json_test {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const nlohmann::json kDocument = {
    {"plant", {{"plugin", "linear"}, {"params", {{"A", {{0.0, 1.0}, {-2.0, -3.0}}}}}}},
    {"reaching", {{"rho", 5.5}, {"on", true}, {"steps", 3}}},
    {"tune", {{"variables", {{{"key", "reaching.rho"}}, {{"key", "smoothing.delta"}}}}}}};

compose::Config sample() {
  return compose::Config::from_json(kDocument, "<dict>", ".");
}

TEST(ComposeConfigJson, FromJsonKeepsEveryValueAsItself) {
  const compose::Config c = sample();
  const toml::table& r = c.root();
  EXPECT_EQ(toml::at_path(r, "plant.plugin").value<std::string>(), "linear");
  EXPECT_EQ(toml::at_path(r, "plant.params.A[1][0]").value<double>(), -2.0);
  EXPECT_EQ(toml::at_path(r, "reaching.rho").value<double>(), 5.5);
  EXPECT_EQ(toml::at_path(r, "reaching.on").value<bool>(), true);
  EXPECT_TRUE(toml::at_path(r, "reaching.steps").is_integer());
  EXPECT_EQ(toml::at_path(r, "reaching.steps").value<std::int64_t>(), 3);
  // An array of objects is an array of tables.
  EXPECT_TRUE(toml::at_path(r, "tune.variables").is_array_of_tables());
  EXPECT_EQ(toml::at_path(r, "tune.variables[1].key").value<std::string>(), "smoothing.delta");
}

TEST(ComposeConfigJson, FromJsonRefusesWhatAConfigurationCannotHoldByDottedKey) {
  nlohmann::json with_null = kDocument;
  with_null["reaching"]["rho"] = nullptr;
  EXPECT_THAT(test::message_of([&] { (void)compose::Config::from_json(with_null, "<d>", "."); }),
              HasSubstr("reaching.rho"));
  nlohmann::json huge = kDocument;
  huge["reaching"]["steps"] = std::numeric_limits<std::uint64_t>::max();
  EXPECT_THAT(test::message_of([&] { (void)compose::Config::from_json(huge, "<d>", "."); }),
              HasSubstr("reaching.steps"));
  EXPECT_THAT(test::message_of([&] {
                (void)compose::Config::from_json(nlohmann::json::array({1, 2}), "<d>", ".");
              }),
              HasSubstr("<d>"));
}

TEST(ComposeConfigJson, JsonToTomlWrapsOneValue) {
  const toml::array one = compose::json_to_toml(nlohmann::json{1.5, 2.5}, "reaching.lambda");
  ASSERT_EQ(one.size(), 1u);
  const toml::array* inner = one.get(0)->as_array();
  ASSERT_NE(inner, nullptr);
  ASSERT_EQ(inner->size(), 2u);
  EXPECT_EQ(inner->get(1)->value<double>(), 2.5);
  EXPECT_THAT(test::message_of([] { (void)compose::json_to_toml(nullptr, "reaching.rho"); }),
              HasSubstr("reaching.rho"));
}

TEST(ComposeConfigJson, SetJsonSetsTheKeyWithItsSource) {
  compose::Config c = sample();
  compose::set_json(c, "reaching.rho", 8.0, "keyword rho");
  compose::set_json(c, "smoothing", {{"delta", 0.25}}, "keyword smoothing");
  EXPECT_EQ(toml::at_path(c.root(), "reaching.rho").value<double>(), 8.0);
  EXPECT_EQ(toml::at_path(c.root(), "smoothing.delta").value<double>(), 0.25);
  EXPECT_EQ(c.top().table("reaching").location("rho").source, "keyword rho");
  EXPECT_THROW(compose::set_json(c, "reaching.rho.x", 1, "keyword"), ConfigError);
  EXPECT_THAT(test::message_of([&] { compose::set_json(c, "reaching.k", nullptr, "kw"); }),
              HasSubstr("reaching.k"));
}

TEST(ComposeConfigJson, QueriesAnswerFromTheDocument) {
  const compose::Config c = sample();
  EXPECT_THAT(compose::table_keys(c, "reaching").value(), ElementsAre("on", "rho", "steps"));
  EXPECT_EQ(compose::table_keys(c, "reaching.rho"), std::nullopt);  // Not a table.
  EXPECT_EQ(compose::table_keys(c, "absent"), std::nullopt);
  EXPECT_TRUE(compose::has_key(c, "reaching.rho"));
  EXPECT_TRUE(compose::has_key(c, "plant.params"));
  EXPECT_FALSE(compose::has_key(c, "reaching.lambda"));
  EXPECT_EQ(compose::string_at(c, "plant.plugin"), std::optional<std::string>("linear"));
  EXPECT_EQ(compose::string_at(c, "reaching.rho"), std::nullopt);  // Not a string.
  EXPECT_EQ(compose::string_at(c, "plant.absent"), std::nullopt);
}

}  // namespace compose_config_json_test
}  // namespace
}  // namespace smc
