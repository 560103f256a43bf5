// Plugin code run in a child process: a library that aborts while it is loaded is listed and
// checked as broken, with the signal's name, and the caller and the other libraries live on.

#include <smc/isolated.h>
#include <smc/plant_check.h>

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <thread>

#include "plugins/plugin_test_util.h"

namespace smc {
namespace {
namespace isolated_test {

namespace fs = std::filesystem;

const fs::path kCrashing = SMC_CRASHING_PLUGIN_DIR;

TEST(RunIsolated, ReturnsTheChildsResult) {
  const IsolatedResult r = run_isolated([] { return std::string(100000, 'x') + "end"; });
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_FALSE(r.threw);
  EXPECT_EQ(r.output.size(), 100003u);
  EXPECT_EQ(r.output.substr(100000), "end");
}

TEST(RunIsolated, ReportsAnExceptionASignalAndAHang) {
  const IsolatedResult threw = run_isolated([]() -> std::string { throw Error("no table"); });
  EXPECT_TRUE(threw.completed);
  EXPECT_TRUE(threw.threw);
  EXPECT_EQ(threw.output, "no table");
  const IsolatedResult aborted = run_isolated([]() -> std::string { std::abort(); });
  EXPECT_FALSE(aborted.completed);
  EXPECT_NE(aborted.failure.find("SIGABRT"), std::string::npos) << aborted.failure;
  // SIGTERM, not SIGSEGV: a sanitizer build turns a segmentation fault into its report and
  // an abort.
  const IsolatedResult term = run_isolated([]() -> std::string {
    std::raise(SIGTERM);
    return "";
  });
  EXPECT_NE(term.failure.find("SIGTERM"), std::string::npos) << term.failure;
  const IsolatedResult hang = run_isolated(
      []() -> std::string {
        std::this_thread::sleep_for(std::chrono::seconds(30));
        return "";
      },
      std::chrono::milliseconds(300));
  EXPECT_FALSE(hang.completed);
  EXPECT_NE(hang.failure.find("hangs"), std::string::npos) << hang.failure;
  const IsolatedResult exited = run_isolated([]() -> std::string { std::exit(3); });
  EXPECT_NE(exited.failure.find("status 3"), std::string::npos) << exited.failure;
}

TEST(IsolatedListing, AnAbortingLibraryIsListedAsBrokenAndTheOthersStill) {
  const auto listings = list_plugins(PluginSearchPath{{kCrashing, test::fixture_dir()}});
  bool aborting = false;
  bool good = false;
  for (const PluginListing& entry : listings) {
    if (entry.path.stem() == "aborting_initializer") {
      aborting = true;
      EXPECT_FALSE(entry.info.has_value());
      EXPECT_NE(entry.error.find("SIGABRT"), std::string::npos) << entry.error;
      EXPECT_NE(entry.error.find("child process"), std::string::npos) << entry.error;
    }
    if (entry.path.stem() == "good_plant") {
      good = true;
      EXPECT_TRUE(entry.error.empty()) << entry.error;
    }
  }
  EXPECT_TRUE(aborting);
  EXPECT_TRUE(good);
}

TEST(IsolatedCheck, AnAbortingLibraryFailsTheCheckWithTheSignal) {
  const PlantCheckReport crashed = check_plugin_isolated(kCrashing / "aborting_initializer.so");
  EXPECT_FALSE(crashed.passed());
  ASSERT_EQ(crashed.items.size(), 1u);
  EXPECT_NE(crashed.items[0].detail.find("SIGABRT"), std::string::npos) << crashed.items[0].detail;
  // A sound library gives the same report in the child as in-process.
  const PlantCheckReport isolated = check_plugin_isolated(test::fixture("good_plant"));
  const PlantCheckReport direct = check_plugin(test::fixture("good_plant"));
  EXPECT_TRUE(isolated.passed());
  EXPECT_EQ(isolated.plant, direct.plant);
  ASSERT_EQ(isolated.items.size(), direct.items.size());
  for (std::size_t i = 0; i < direct.items.size(); ++i) {
    EXPECT_EQ(isolated.items[i].level, direct.items[i].level);
    EXPECT_EQ(isolated.items[i].check, direct.items[i].check);
    EXPECT_EQ(isolated.items[i].detail, direct.items[i].detail);
  }
}

}  // namespace isolated_test
}  // namespace
}  // namespace smc
