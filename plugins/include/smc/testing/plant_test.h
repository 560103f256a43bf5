#pragma once
/// @file plant_test.h
/// GoogleTest helpers for plant authors: the same consistency check as
/// `smc plugins --check PATH`, as an assertion.
///
/// @code
///   #include <smc/testing/plant_test.h>
///   TEST(MyPlant, IsConsistent) { EXPECT_TRUE(smc::testing::plugin_is_consistent(MY_PLUGIN)); }
/// @endcode

#include <gtest/gtest.h>

#include <smc/plant_check.h>
#include <filesystem>

namespace smc::testing {

/// Success when every check of check_plugin() passes (warnings allowed); otherwise the failure
/// message is the whole report.
inline ::testing::AssertionResult plugin_is_consistent(const std::filesystem::path& library,
                                                       const ParameterSet& params = {}) {
  const PlantCheckReport report = check_plugin(library, params);
  if (report.passed()) return ::testing::AssertionSuccess() << format_report(report);
  return ::testing::AssertionFailure() << format_report(report);
}

/// The same for a plant object (configured), without loading a library.
inline ::testing::AssertionResult plant_is_consistent(const Plant& plant) {
  const PlantCheckReport report = check_plant(plant);
  if (report.passed()) return ::testing::AssertionSuccess() << format_report(report);
  return ::testing::AssertionFailure() << format_report(report);
}

}  // namespace smc::testing
