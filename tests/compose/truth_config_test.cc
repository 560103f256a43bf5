// truth_config.cc: the nominal model and the truth kept apart (truth_config.h): the keys a
// study sets, the words of its reports, the refusal of a nominal study whose design reads the
// truth, and the truth plant itself on the real aircraft plugin.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/compose/design_config.h>
#include <smc/compose/truth_config.h>

#include "support/expect.h"
#include "support/toml_at.h"

namespace smc {
namespace {
namespace compose_truth_config_test {

using compose::StudyDesign;
using ::testing::HasSubstr;

TEST(ComposeTruthConfig, APlantParameterIsTheTruthsUnlessTheStudyRedesigns) {
  EXPECT_EQ(compose::study_key("plant.params.dB_LO", StudyDesign::kNominal), "plant.truth.dB_LO");
  EXPECT_EQ(compose::study_key("plant.params.A[1][0]", StudyDesign::kNominal),
            "plant.truth.A[1][0]");
  EXPECT_EQ(compose::study_key("plant.params.dB_LO", StudyDesign::kRedesigned),
            "plant.params.dB_LO");
  for (const StudyDesign d : {StudyDesign::kNominal, StudyDesign::kRedesigned}) {
    EXPECT_EQ(compose::study_key("reaching.rho", d), "reaching.rho");
    EXPECT_EQ(compose::study_key("plant.plugin", d), "plant.plugin");
  }
  EXPECT_TRUE(compose::is_truth_key("plant.truth.dB_LO"));
  EXPECT_TRUE(compose::is_truth_key(compose::study_key("plant.params.x", StudyDesign::kNominal)));
  EXPECT_FALSE(compose::is_truth_key("plant.params.dB_LO"));
  EXPECT_FALSE(compose::is_truth_key("plant.truthy"));
}

TEST(ComposeTruthConfig, TheWordsOfEachDesign) {
  EXPECT_EQ(compose::row_word(StudyDesign::kNominal), "nominal");
  EXPECT_EQ(compose::row_word(StudyDesign::kRedesigned), "redesigned");
  EXPECT_THAT(compose::describe(StudyDesign::kNominal), HasSubstr("nominal"));
  EXPECT_THAT(compose::describe(StudyDesign::kRedesigned), HasSubstr("redesigned"));
}

TEST(ComposeTruthConfig, ANominalStudyOfTheTruthMayNotDesignFromTheTruth) {
  const compose::Config from_truth =
      compose::Config::from_string("[uncertainty]\nfrom_truth = true\n", "<test>", ".");
  const std::vector<std::string> keys = {"reaching.rho", "plant.truth.dB_LO"};
  const std::string message = test::message_of(
      [&] { compose::check_nominal_study(from_truth, keys, StudyDesign::kNominal, "montecarlo"); });
  EXPECT_THAT(message, HasSubstr("montecarlo: varies plant.truth.dB_LO"));
  EXPECT_THAT(message, HasSubstr("delta_A"));
  EXPECT_THAT(message, HasSubstr("redesign = true"));
  // Redesigned, without from_truth, or without a truth key: nothing to refuse.
  EXPECT_NO_THROW(
      compose::check_nominal_study(from_truth, keys, StudyDesign::kRedesigned, "montecarlo"));
  EXPECT_NO_THROW(compose::check_nominal_study(from_truth, {"reaching.rho"}, StudyDesign::kNominal,
                                               "montecarlo"));
  const compose::Config plain =
      compose::Config::from_string("[uncertainty]\nfrom_truth = false\n", "<test>", ".");
  EXPECT_NO_THROW(compose::check_nominal_study(plain, keys, StudyDesign::kNominal, "montecarlo"));
}

class ComposeTruthPlant : public ::testing::Test {
 protected:
  LoadedPlant load(const compose::Config& c) {
    path_.folders = {SMC_REAL_PLUGIN_DIR};
    return compose::load_configured_plant(c, c.top().table("plant"), path_);
  }
  PluginSearchPath path_;
};

TEST_F(ComposeTruthPlant, WithoutATruthThePlantIsTheNominalOne) {
  const compose::Config c =
      compose::Config::from_string("[plant]\nplugin = \"aircraft_longitudinal\"\n", "<test>", ".");
  const LoadedPlant nominal = load(c);
  const compose::TruthPlant truth = compose::load_truth_plant(c.top().table("plant"), nominal);
  EXPECT_EQ(truth.plant.get(), nominal.plant.get());
  EXPECT_TRUE(truth.overrides.values().empty());
}

TEST_F(ComposeTruthPlant, TheTruthDiffersByItsParametersOnly) {
  const compose::Config c = compose::Config::from_string(
      "[plant]\nplugin = \"aircraft_longitudinal\"\n[plant.truth]\ndB_LO = -0.25\n", "<test>", ".");
  const LoadedPlant nominal = load(c);
  const compose::TruthPlant truth = compose::load_truth_plant(c.top().table("plant"), nominal);
  ASSERT_NE(truth.plant, nullptr);
  EXPECT_NE(truth.plant.get(), nominal.plant.get());
  ASSERT_TRUE(truth.overrides.has("dB_LO"));
  EXPECT_EQ(truth.overrides.scalar("dB_LO"), -0.25);
  EXPECT_EQ(truth.plant->info().state_names, nominal.plant->info().state_names);
}

TEST_F(ComposeTruthPlant, AnUnknownTruthKeyIsRefusedWithTheNearest) {
  const std::string text =
      "[plant]\nplugin = \"aircraft_longitudinal\"\n[plant.truth]\ndB_L0 = -0.25\n";
  const compose::Config c = compose::Config::from_string(text, "<test>", ".");
  const LoadedPlant nominal = load(c);
  const std::string message =
      test::message_of([&] { (void)compose::load_truth_plant(c.top().table("plant"), nominal); });
  EXPECT_THAT(message, HasSubstr("dB_L0"));
  EXPECT_THAT(message, HasSubstr("dB_LO"));
  EXPECT_THROW((void)compose::load_truth_plant(c.top().table("plant"), nominal), UnknownKeyError);
}

}  // namespace compose_truth_config_test
}  // namespace
}  // namespace smc
