// check_plugin / check_plant: every broken fixture is flagged with its reason, the good and the
// shipped plants pass.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/plant_check.h>
#include <smc/testing/plant_test.h>

#include "plugin_test_util.h"

namespace smc {
namespace {
namespace plant_check_test {

using Level = PlantCheckItem::Level;
using test::fixture;
using test::real_plugin;

// The first failed item, as "check: detail".
std::string first_failure(const PlantCheckReport& r) {
  for (const auto& item : r.items) {
    if (item.level == Level::kFailure) return item.check + ": " + item.detail;
  }
  return "(none)";
}

TEST(PlantCheck, FlagsEachBrokenFixtureWithItsReason) {
  const std::pair<const char*, const char*> broken[] = {
      {"bad_abi_version",
       "load: ABI mismatch: 'bad_abi_version.so' was built for smc plugin ABI "
       "version 999, but this program uses ABI version"},
      {"bad_eigen", "load: ABI mismatch"},
      {"missing_symbol", "load: not an smc plugin"},
      {"no_factory", "load: not an smc plugin"},
      {"throwing_factory", "calibration table missing"},
      {"duplicate_names", "appears twice"},
      {"wrong_name", "someone_else"},
      {"nan_model", "non-finite nominal model"},
      {"wrong_dims", "A 3x3"},
      {"no_states", "no states"},
      {"bad_param_spec", "declares parameter 'K' as a matrix"},
      {"inconsistent_model",
       "linear model vs derivatives: A(x2, x1) is off by 3 from the linearized derivatives"},
      {"nan_derivatives", "derivatives: non-finite near the operating point"},
      {"stateful_derivatives", "derivatives: two calls with the same arguments differ"},
      {"wrong_rk4_step", "rk4 step: the plant's own RK4 step differs from RK4 through its"},
  };
  for (const auto& [stem, reason] : broken) {
    const PlantCheckReport r = check_plugin(fixture(stem));
    EXPECT_FALSE(r.passed()) << stem;
    EXPECT_THAT(first_failure(r), ::testing::HasSubstr(reason)) << stem;
    EXPECT_THAT(format_report(r), ::testing::HasSubstr("FAILED")) << stem;
  }
}

TEST(PlantCheck, PassesTheGoodAndTheShippedPlants) {
  for (const auto& path : {fixture("good_plant"), fixture("throwing_derivatives"),
                           real_plugin("aircraft_longitudinal"), real_plugin("inverted_pendulum"),
                           real_plugin("maglev")}) {
    EXPECT_TRUE(testing::plugin_is_consistent(path)) << path;
  }
  // The aircraft steps itself (SMC_PLANT_RK4_STEP), the good fixture through its derivatives.
  const auto rk4_item = [](const PlantCheckReport& r) {
    for (const PlantCheckItem& item : r.items) {
      if (item.check == "rk4 step") return item;
    }
    return PlantCheckItem{Level::kFailure, "rk4 step", "missing"};
  };
  const PlantCheckItem own = rk4_item(check_plugin(real_plugin("aircraft_longitudinal")));
  EXPECT_EQ(own.level, Level::kPass);
  EXPECT_THAT(own.detail, ::testing::HasSubstr("RK4 through derivatives at 16 points"));
  const PlantCheckItem none = rk4_item(check_plugin(fixture("good_plant")));
  EXPECT_EQ(none.level, Level::kPass);
  EXPECT_THAT(none.detail, ::testing::HasSubstr("none of its own"));
  // `linear` needs A and B: loaded, not checkable without them, a warning and not a failure.
  const PlantCheckReport linear = check_plugin(real_plugin("linear"));
  EXPECT_TRUE(linear.passed());
  ASSERT_EQ(linear.items.size(), 1u);
  EXPECT_EQ(linear.items[0].level, Level::kWarning);
  EXPECT_THAT(linear.items[0].detail, ::testing::HasSubstr("needs parameter 'A'"));
  // With its parameters it is checked through.
  ParameterSet p;
  p.set("A", Eigen::MatrixXd{{0.0, 1.0}, {-1.0, -1.0}});
  p.set("B", Eigen::MatrixXd{{0.0}, {1.0}});
  const PlantCheckReport configured = check_plugin(real_plugin("linear"), p);
  EXPECT_TRUE(configured.passed()) << format_report(configured);
  EXPECT_GT(configured.items.size(), 5u);
}

TEST(PlantCheck, ANominalModelThatIsNotTheTruthsJacobianIsAWarningWithItsSize) {
  // The aircraft with a perturbed truth: its nominal model, on purpose, no longer matches the
  // derivatives, and the plant no longer claims it does.
  ParameterSet p;
  p.set("dA_LO", 0.5);
  const PlantCheckReport r = check_plugin(real_plugin("aircraft_longitudinal"), p);
  EXPECT_TRUE(r.passed()) << format_report(r);
  bool warned = false;
  for (const auto& item : r.items) {
    if (item.check == "linear model vs derivatives") {
      EXPECT_EQ(item.level, Level::kWarning);
      EXPECT_THAT(item.detail,
                  ::testing::HasSubstr("differs from the linearized derivatives by up to"));
      warned = true;
    }
  }
  EXPECT_TRUE(warned);
  // inconsistent_model claims an exact Jacobian: its mismatch stays a failure (see above).
}

}  // namespace plant_check_test
}  // namespace
}  // namespace smc
