// The template's own tests: smc's consistency check, and the physics the model must obey.

#include <gtest/gtest.h>

#include <smc/plugin_loader.h>
#include <smc/testing/plant_test.h>

namespace {

TEST(MassSpringDamper, PassesSmcsConsistencyCheck) {
  EXPECT_TRUE(smc::testing::plugin_is_consistent(PLUGIN_FILE));
}

TEST(MassSpringDamper, LinearModelIsTheTextbookOne) {
  const smc::LoadedPlant p = smc::load_plant_library(PLUGIN_FILE, {});
  const smc::LinearModel model = p.plant->linear_model();
  // x'' = -k/m x - c/m x' + F/m with the defaults m = 1, k = 4, c = 0.4.
  EXPECT_NEAR(model.A(1, 0), -4.0, 1e-8);
  EXPECT_NEAR(model.A(1, 1), -0.4, 1e-8);
  EXPECT_NEAR(model.B(1, 0), 1.0, 1e-8);
}

}  // namespace
