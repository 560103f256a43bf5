// `smc plugins`: the listing a user sees.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <algorithm>
#include <set>
#include <sstream>

#include <support/run_command.h>
#include <nlohmann/json.hpp>

namespace smc {
namespace {
namespace plugins_command_test {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(PluginsCommand, ListsTheShippedPlantsWithVersionAndDimensions) {
  const test::CommandResult r = test::run_smc("plugins --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  bool aircraft = false;
  bool linear = false;
  for (const auto& p : j["plugins"]) {
    if (p.value("name", "") == "aircraft_longitudinal") {
      aircraft = true;
      EXPECT_EQ(p["states"], 8);
      EXPECT_EQ(p["inputs"], 2);
      EXPECT_EQ(p["version"], "1.0.0");
      EXPECT_THAT(p["path"].get<std::string>(), HasSubstr("aircraft_longitudinal.so"));
    }
    if (p.value("name", "") == "linear") {
      linear = true;
      EXPECT_EQ(p["states"], -1);  // dimensions come from the parameters A and B
    }
  }
  EXPECT_TRUE(aircraft);
  EXPECT_TRUE(linear);
  EXPECT_FALSE(j["search_path"].empty());
}

TEST(PluginsCommand, TableShowsSearchPathAndPlants) {
  const test::CommandResult r = test::run_smc("plugins");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Plugin search path"));
  EXPECT_THAT(r.out, HasSubstr("aircraft_longitudinal   1.0.0     8       2"));
}

TEST(PluginsCommand, PluginPathFolderIsSearchedFirst) {
  test::TempDir dir;
  const test::CommandResult r =
      test::run_smc("plugins --json", "SMC_PLUGIN_PATH='" + dir.path().string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["search_path"][0], dir.path().string());
}

TEST(Plugins, OnePluginIsShownWithItsParametersStatesInputsAndOperatingPoint) {
  const test::CommandResult r = test::run_smc("plugins aircraft_longitudinal");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* part :
       {"aircraft_longitudinal 1.0.0", "Parameters", "dB_LO", "default 0", "elevator_bandwidth",
        "rad/s", "States (operating point)", "ft/s", "Inputs (limits, operating point)", "dE_cmd",
        "[-0.436332, 0.261799]", "the exact Jacobian"}) {
    EXPECT_THAT(r.out, HasSubstr(part)) << r.out;
  }
  const test::CommandResult j = test::run_smc("plugins aircraft_longitudinal --json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const nlohmann::json card = nlohmann::json::parse(j.out);
  EXPECT_EQ(card["states"].size(), 8u);
  EXPECT_EQ(card["inputs"][0]["unit"], "rad");
  EXPECT_TRUE(card["inputs"][1]["min"].is_null());  // The throttle has no limit.
  // `linear` takes its states from A and B: its parameters are still shown.
  const test::CommandResult linear = test::run_smc("plugins linear");
  ASSERT_EQ(linear.exit_code, 0) << linear.err;
  EXPECT_THAT(linear.out, HasSubstr("required"));
  EXPECT_THAT(linear.out, HasSubstr("Its states and inputs come from its parameters"));
  const test::CommandResult typo = test::run_smc("plugins aircraft_longitudinl");
  EXPECT_EQ(typo.exit_code, 1);
  EXPECT_THAT(typo.err, HasSubstr("did you mean 'aircraft_longitudinal'?"));
}

// A long unit ("N m^2/A^2") or one with a multi-byte character ("N·m") keeps the columns
// apart: every description starts in the same character column, two spaces or more after the
// unit.
TEST(Plugins, LongUnitsKeepTheColumnsApart) {
  for (const char* plant : {"maglev", "flexible_joint"}) {
    const test::CommandResult r = test::run_smc(std::string("plugins ") + plant);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json card =
        nlohmann::json::parse(test::run_smc(std::string("plugins --json ") + plant).out);
    std::istringstream lines(r.out);
    std::set<std::size_t> columns;
    for (std::string line; std::getline(lines, line);) {
      for (const auto& p : card["parameters"]) {
        const std::string unit = p["unit"].get<std::string>();
        const std::string description = p["description"].get<std::string>();
        const std::size_t at = line.find(description);
        if (line.rfind("  " + p["name"].get<std::string>() + " ", 0) != 0 ||
            at == std::string::npos)
          continue;
        // The unit, then at least two spaces, then the description.
        const std::string before = line.substr(0, at);
        const std::string trimmed = before.substr(0, before.find_last_not_of(' ') + 1);
        EXPECT_GE(before.size() - trimmed.size(), 2u) << line;
        EXPECT_EQ(trimmed.substr(trimmed.size() - unit.size()), unit) << line;
        // Characters, not bytes, before the description.
        columns.insert(static_cast<std::size_t>(std::count_if(
            before.begin(), before.end(), [](char ch) { return (ch & 0xC0) != 0x80; })));
      }
    }
    EXPECT_EQ(columns.size(), 1u) << r.out;
  }
}

TEST(Config, ShowPrintsTheEffectiveConfigurationAndUnsetDropsAKey) {
  const test::CommandResult shown =
      test::run_smc("config show --set reaching.rho=3 --unset smoothing.delta");
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_THAT(shown.out, HasSubstr("rho = 3"));
  EXPECT_THAT(shown.out, Not(HasSubstr("delta =")));
  EXPECT_THAT(shown.out, HasSubstr("plugin = 'aircraft_longitudinal'"));
  // A changed law leaves the old law's keys: the error says how to drop them, and --unset does.
  const test::CommandResult stale = test::run_smc(
      "design --set reaching.law=super_twisting "
      "--set reaching.k1=2 --set reaching.k2=1");
  EXPECT_EQ(stale.exit_code, 1);
  EXPECT_THAT(stale.err, HasSubstr("unknown key 'lambda' in [reaching]"));
  EXPECT_THAT(stale.err, HasSubstr("drop the key with --unset reaching.lambda"));
  const test::CommandResult fixed = test::run_smc(
      "design --set reaching.law=super_twisting --set reaching.k1=2 "
      "--set reaching.k2=1 --unset reaching.lambda --unset reaching.rho");
  EXPECT_EQ(fixed.exit_code, 0) << fixed.err;
  const test::CommandResult missing = test::run_smc("config show --unset reaching.lamda");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.err, HasSubstr("--unset reaching.lamda: the configuration"));
  EXPECT_THAT(missing.err, HasSubstr("did you mean 'reaching.lambda'?"));
  // An error a --set caused names that --set, not the file.
  const test::CommandResult set = test::run_smc("design --set reaching.rho=-1");
  EXPECT_EQ(set.exit_code, 1);
  EXPECT_THAT(set.err, HasSubstr("--set reaching.rho=-1: reaching.rho: must be >= 0"));
  // One spelling for an output: -o and --out, for a file (design) as for a folder.
  test::TempDir tmp;
  EXPECT_EQ(test::run_smc("design --out '" + (tmp.path() / "d.txt").string() + "'").exit_code, 0);
  EXPECT_THAT(test::read_file(tmp.path() / "d.txt"), HasSubstr("Surface    lqr"));
  const test::CommandResult action = test::run_smc("config shwo");
  EXPECT_EQ(action.exit_code, 1);
  EXPECT_THAT(action.err, HasSubstr("unknown action 'shwo'"));
}

}  // namespace plugins_command_test
}  // namespace
}  // namespace smc

namespace smc {
namespace {
namespace plugins_command_test {

// A library that aborts in a static initializer used to kill `smc plugins` (SIGABRT) before
// anything was printed; now it is one broken entry, probed in a child process.
TEST(PluginsCommand, AnAbortingLibraryDoesNotTakeTheListingDown) {
  const std::string path = std::string("SMC_PLUGIN_PATH=") + SMC_CRASHING_PLUGIN_DIR;
  const test::CommandResult r = test::run_smc("plugins --json", path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  bool aborting = false;
  bool aircraft = false;
  for (const auto& p : j["plugins"]) {
    const std::string file = p["path"].get<std::string>();
    if (file.find("aborting_initializer.so") != std::string::npos) {
      aborting = true;
      EXPECT_THAT(p.dump(), HasSubstr("SIGABRT"));
    }
    if (p.value("name", "") == "aircraft_longitudinal") aircraft = true;
  }
  EXPECT_TRUE(aborting) << r.out;
  EXPECT_TRUE(aircraft) << r.out;
  const test::CommandResult table = test::run_smc("plugins", path);
  EXPECT_EQ(table.exit_code, 0);
  EXPECT_THAT(table.out, HasSubstr("SIGABRT"));
  const test::CommandResult check = test::run_smc(
      std::string("plugins --check ") + SMC_CRASHING_PLUGIN_DIR + "/aborting_initializer.so");
  EXPECT_EQ(check.exit_code, 1);
  EXPECT_THAT(check.out, HasSubstr("SIGABRT"));
  EXPECT_THAT(check.out, HasSubstr("FAILED"));
}

TEST(Cli, VersionIsTheProjectVersion) {
  const test::CommandResult r = test::run_smc("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, std::string("smc ") + SMC_PROJECT_VERSION + "\n");
}

TEST(Cli, AMisspeltCommandIsNamedWithTheNearestOne) {
  const test::CommandResult r = test::run_smc("simulat");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("no command named 'simulat' (did you mean 'simulate'?)"));
  EXPECT_THAT(r.err, HasSubstr("codegen, compare, components, config, design, montecarlo, "
                               "new-plant, plot, plugins, reproduce, simulate, trim, tune"));
  const test::CommandResult bare = test::run_smc("");
  EXPECT_EQ(bare.exit_code, 2);
  EXPECT_THAT(bare.err,
              HasSubstr("give a command; the commands are: codegen, compare, components"));
  const test::CommandResult help = test::run_smc("--help");
  EXPECT_EQ(help.exit_code, 0);
  // Help promises only commands that exist: none of the studies to come.
  for (const char* missing : {"mpi", "python"}) {
    EXPECT_THAT(help.out, Not(HasSubstr(missing)));
  }
  for (const char* command :
       {"codegen", "compare", "components", "config", "design", "montecarlo", "new-plant", "plot",
        "plugins", "reproduce", "simulate", "trim", "tune"}) {
    EXPECT_THAT(help.out, HasSubstr(command));
  }
}

}  // namespace plugins_command_test
}  // namespace
}  // namespace smc
