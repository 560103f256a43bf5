// compare_config.cc: [compare] read into axes of variants (read_compare), the default columns,
// and the configuration of one cell (cell_config), as compare_config.h states them.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/compose/compare_config.h>

#include "support/expect.h"
#include "support/toml_at.h"

namespace smc {
namespace {
namespace compose_compare_config_test {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::string kBase = R"(
[plant]
plugin = "aircraft_longitudinal"
[plant.params]
dB_LO = 0.0
[surface]
designer = "lqr"
Q = "identity"
[reaching]
rho = 10.0
k1 = 1.0
)";

const std::string kCompare = R"(
[compare]
rank_by = "reaching_time"
metrics = ["reaching_time", "tracking.h.iae"]
[[compare.surface]]
name = "lqr"
[[compare.surface]]
name = "place"
set = { "surface.designer" = "pole_placement", "surface.poles" = [-1.3, -2.6] }
unset = ["surface.Q"]
[[compare.reaching]]
name = "soft"
set = { reaching = { k1 = 2.0 } }
tuned = true
[[compare.scenario]]
name = "dB25"
set = { "plant.params.dB_LO" = -0.25 }
)";

compose::Config config(const std::string& compare) {
  return compose::Config::from_string(kBase + compare, "<test>", ".");
}

std::string refusal(const std::string& compare) {
  return test::message_of([&] { (void)compose::read_compare(config(compare)); });
}

TEST(ComposeCompareConfig, TheAxesAreTheFilesInItsOrderWithTheirSets) {
  const compose::CompareSetup s = compose::read_compare(config(kCompare));
  EXPECT_EQ(s.rank_by, "reaching_time");
  EXPECT_THAT(s.metrics, ElementsAre("reaching_time", "tracking.h.iae"));
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[0].name, "surface");
  EXPECT_EQ(s.axes[1].name, "reaching");
  ASSERT_EQ(s.axes[0].choices.size(), 2u);
  const compose::CompareChoice& lqr = s.axes[0].choices[0];
  EXPECT_EQ(lqr.name, "lqr");
  EXPECT_TRUE(lqr.keys.empty());
  const compose::CompareChoice& place = s.axes[0].choices[1];
  EXPECT_EQ(place.name, "place");
  EXPECT_EQ(place.where, "compare.surface[1]");
  std::vector<std::string> keys = place.keys;
  std::sort(keys.begin(), keys.end());
  ASSERT_EQ(keys, (std::vector<std::string>{"surface.designer", "surface.poles"}));
  for (std::size_t i = 0; i < place.keys.size(); ++i) {
    if (place.keys[i] == "surface.designer") {
      EXPECT_EQ(place.values.get(i)->value<std::string>(), "pole_placement");
    } else {
      EXPECT_EQ(place.values.get(i)->as_array()->get(1)->value<double>(), -2.6);
    }
  }
  EXPECT_THAT(place.unset, ElementsAre("surface.Q"));
  EXPECT_FALSE(place.tuned);
  // A nested table in `set` is walked down to its leaves.
  const compose::CompareChoice& soft = s.axes[1].choices.at(0);
  EXPECT_THAT(soft.keys, ElementsAre("reaching.k1"));
  EXPECT_EQ(soft.values.get(0)->value<double>(), 2.0);
  EXPECT_TRUE(soft.tuned);
}

TEST(ComposeCompareConfig, AScenariosPlantParameterPerturbsTheTruthUnlessItRedesigns) {
  const compose::CompareSetup s = compose::read_compare(config(kCompare));
  ASSERT_EQ(s.scenarios.size(), 1u);
  EXPECT_EQ(s.scenarios[0].name, "dB25");
  EXPECT_THAT(s.scenarios[0].keys, ElementsAre("plant.truth.dB_LO"));
  EXPECT_EQ(s.scenarios[0].design, compose::StudyDesign::kNominal);
  const compose::CompareSetup r = compose::read_compare(config(R"(
[compare]
redesign = true
[[compare.surface]]
name = "lqr"
[[compare.scenario]]
name = "dB25"
set = { "plant.params.dB_LO" = -0.25 }
)"));
  EXPECT_THAT(r.scenarios.at(0).keys, ElementsAre("plant.params.dB_LO"));
  EXPECT_EQ(r.scenarios.at(0).design, compose::StudyDesign::kRedesigned);
}

TEST(ComposeCompareConfig, WithoutScenariosTheGridFliesOneNominal) {
  const compose::CompareSetup s = compose::read_compare(config(R"(
[compare]
[[compare.reaching]]
name = "a"
[[compare.reaching]]
name = "b"
)"));
  ASSERT_EQ(s.scenarios.size(), 1u);
  EXPECT_EQ(s.scenarios[0].name, "nominal");
  EXPECT_TRUE(s.scenarios[0].keys.empty());
  EXPECT_TRUE(s.rank_by.empty());  // Read as given; check_metric_columns fills it in.
  EXPECT_TRUE(s.metrics.empty());
}

TEST(ComposeCompareConfig, EachBadInputIsRefusedAtItsKey) {
  EXPECT_THAT(refusal(""), HasSubstr("no [compare] section"));
  const std::string only_scenario = "[compare]\n[[compare.scenario]]\nname = \"a\"\n";
  EXPECT_THAT(refusal(only_scenario), HasSubstr("at least one design axis"));
  const std::string empty_axis = "[compare]\nreaching = []\n[[compare.surface]]\nname = \"a\"\n";
  EXPECT_THAT(refusal(empty_axis),
              HasSubstr(test::toml_at(kBase + empty_axis, "reaching = []", "[]") +
                        ": compare.reaching: is an empty axis"));
  const std::string not_axis = "[compare]\nrnak_by = \"x\"\n[[compare.surface]]\nname = \"a\"\n";
  EXPECT_THAT(refusal(not_axis),
              HasSubstr(test::toml_at(kBase + not_axis, "rnak_by", "\"x\"") + ": compare.rnak_by"));
  const std::string twice =
      "[compare]\n[[compare.surface]]\nname = \"a\"\n[[compare.surface]]\nname = 'a'\n";
  EXPECT_THAT(refusal(twice), HasSubstr(test::toml_at(kBase + twice, "name = 'a'", "'a'") +
                                        ": compare.surface[1].name"));
  const std::string bad_name = "[compare]\n[[compare.surface]]\nname = \"../x\"\n";
  EXPECT_THAT(refusal(bad_name), HasSubstr(test::toml_at(kBase + bad_name, "name", "\"../x\"") +
                                           ": compare.surface[0].name"));
  const std::string set_not_table = "[compare]\n[[compare.surface]]\nname = \"a\"\nset = 3\n";
  EXPECT_THAT(refusal(set_not_table),
              HasSubstr(test::toml_at(kBase + set_not_table, "set = 3", "3") +
                        ": compare.surface[0].set: must be a table"));
  const std::string bad_unset =
      "[compare]\n[[compare.surface]]\nname = \"a\"\nunset = [\"surface.QQ\"]\n";
  EXPECT_THAT(refusal(bad_unset), HasSubstr("no key 'surface.QQ'"));
  const std::string unknown = "[compare]\n[[compare.surface]]\nname = \"a\"\nsett = {}\n";
  EXPECT_THAT(refusal(unknown),
              HasSubstr(test::toml_at(kBase + unknown, "sett", "{}") +
                        ": unknown key 'sett' in [compare.surface[0]] (did you mean 'set'?)"));
  const std::string tuned_scenario =
      "[compare]\n[[compare.surface]]\nname = \"a\"\n[[compare.scenario]]\nname = \"s\"\n"
      "tuned = true\n";
  EXPECT_THAT(refusal(tuned_scenario),
              HasSubstr("compare.scenario[0]: a scenario cannot be tuned"));
}

TEST(ComposeCompareConfig, AnUnsetOfAKeyOnlyAVariantSetsIsAccepted) {
  EXPECT_NO_THROW((void)compose::read_compare(config(R"(
[compare]
[[compare.surface]]
name = "poles"
set = { "surface.poles" = [-1.0, -2.0] }
[[compare.reaching]]
name = "no_poles"
unset = ["surface.poles"]
)")));
}

TEST(ComposeCompareConfig, ACellIsTheBaseWithUnsetsThenSetsInAxisOrder) {
  const compose::Config base = config(kCompare);
  const compose::CompareSetup s = compose::read_compare(base);
  const compose::Config cell = compose::cell_config(base, s, {1, 0}, 0);
  const toml::table& r = cell.root();
  EXPECT_EQ(toml::at_path(r, "surface.designer").value<std::string>(), "pole_placement");
  EXPECT_EQ(toml::at_path(r, "surface.poles[0]").value<double>(), -1.3);
  EXPECT_EQ(toml::at_path(r, "surface.Q").node(), nullptr);
  EXPECT_EQ(toml::at_path(r, "reaching.k1").value<double>(), 2.0);
  EXPECT_EQ(toml::at_path(r, "reaching.rho").value<double>(), 10.0);  // The rest kept.
  EXPECT_EQ(toml::at_path(r, "plant.truth.dB_LO").value<double>(), -0.25);
  EXPECT_EQ(toml::at_path(r, "plant.params.dB_LO").value<double>(), 0.0);
  // The same configuration as the command line's --unset then --set.
  compose::Config by_hand = base;
  by_hand.remove_key("surface.Q");
  by_hand.apply_override("surface.designer=\"pole_placement\"");
  by_hand.apply_override("surface.poles=[-1.3, -2.6]");
  by_hand.apply_override("reaching.k1=2.0");
  by_hand.apply_override("plant.truth.dB_LO=-0.25");
  EXPECT_EQ(cell.toml_text(), by_hand.toml_text());
  // Without a scenario: the variant alone; the base is untouched.
  const compose::Config alone = compose::cell_config(base, s, {0, 0}, std::nullopt);
  EXPECT_EQ(toml::at_path(alone.root(), "plant.truth").node(), nullptr);
  EXPECT_EQ(toml::at_path(base.root(), "reaching.k1").value<double>(), 1.0);
}

TEST(ComposeCompareConfig, ACellKeyThatCannotBeSetNamesTheVariant) {
  const compose::Config base = config(R"(
[compare]
[[compare.surface]]
name = "deep"
set = { "reaching.rho.x" = 1.0 }
)");
  const compose::CompareSetup s = compose::read_compare(base);
  const std::string message =
      test::message_of([&] { (void)compose::cell_config(base, s, {0}, std::nullopt); });
  EXPECT_THAT(message, HasSubstr("compare.surface[0] ('deep')"));
}

TEST(ComposeCompareConfig, TheDefaultColumnsCoverEveryTrackedOutputAndInput) {
  PlantInfo info;
  info.input_names = {"dE", "dT"};
  const std::vector<std::string> tracked = {"h", "V"};
  const std::vector<std::string> m = compose::default_compare_metrics(info, tracked);
  const auto has = [&](const std::string& path) {
    return std::find(m.begin(), m.end(), path) != m.end();
  };
  for (const std::string& y : tracked) {
    for (const char* metric : {"iae", "max_abs_final", "overshoot", "settling_time"}) {
      EXPECT_TRUE(has("tracking." + y + "." + metric)) << y << " " << metric;
    }
  }
  for (const std::string& u : info.input_names) {
    EXPECT_TRUE(has("chatter.inputs." + u + ".total_variation_rate")) << u;
    EXPECT_TRUE(has("chatter.inputs." + u + ".high_frequency_fraction")) << u;
    EXPECT_TRUE(has("saturation_fraction." + u)) << u;
    EXPECT_TRUE(has("effort." + u + ".rms")) << u;
  }
  EXPECT_TRUE(has("reaching_time"));
  EXPECT_EQ(m.size(), 4 * tracked.size() + 4 * info.input_names.size() + 1);
  EXPECT_EQ(m.front(), "tracking.h.iae");  // The response first: the default ranking.
}

}  // namespace compose_compare_config_test
}  // namespace
}  // namespace smc
