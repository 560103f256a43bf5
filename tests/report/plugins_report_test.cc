// plugins_report.cc: `smc plugins` and `smc plugins --check` (plugins_report.h): the listing's
// JSON is the listing given (a broken library with its error), the table shows every entry,
// and a check of a plugin that cannot be found or loaded is a report with one failure.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/report/plugins_report.h>
#include <unistd.h>
#include <filesystem>

#include <fstream>
#include <sstream>

#include "support/expect.h"
#include "support/real_plugins.h"

namespace smc {
namespace {
namespace report_plugins_report_test {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A listing written here: one good plant of fixed size, one of parameter-dependent size, one
// broken library.
std::vector<PluginListing> listing() {
  PluginListing good;
  good.path = "/plugins/alpha.so";
  good.info = PlantInfo{};
  good.info->name = "alpha";
  good.info->version = "1.2.3";
  good.info->description = "A plant named alpha";
  good.version = "1.2.3";
  good.states = 4;
  good.inputs = 2;
  PluginListing sized;
  sized.path = "/plugins/beta.so";
  sized.info = PlantInfo{};
  sized.info->name = "beta";
  sized.info->version = "0.1.0";
  sized.version = "0.1.0";
  PluginListing broken;
  broken.path = "/plugins/gamma.so";
  broken.error = "undefined symbol: smc_plugin_abi";
  return {good, sized, broken};
}

PluginSearchPath two_folders() {
  PluginSearchPath path;
  path.folders = {"/plugins", "/more/plugins"};
  return path;
}

TEST(ReportPluginsJson, TheJsonIsTheListingGiven) {
  const nlohmann::json j =
      nlohmann::json::parse(report::plugins_json(listing(), two_folders()).dump());
  EXPECT_EQ(j["search_path"].get<std::vector<std::string>>(),
            (std::vector<std::string>{"/plugins", "/more/plugins"}));
  ASSERT_EQ(j["plugins"].size(), 3u);
  const nlohmann::json& alpha = j["plugins"][0];
  EXPECT_EQ(alpha["path"], "/plugins/alpha.so");
  EXPECT_EQ(alpha["name"], "alpha");
  EXPECT_EQ(alpha["version"], "1.2.3");
  EXPECT_EQ(alpha["description"], "A plant named alpha");
  EXPECT_EQ(alpha["states"].get<long>(), 4);
  EXPECT_EQ(alpha["inputs"].get<long>(), 2);
  EXPECT_FALSE(alpha.contains("error"));
  const nlohmann::json& beta = j["plugins"][1];
  EXPECT_EQ(beta["name"], "beta");
  EXPECT_EQ(beta["states"].get<long>(), -1);  // Depends on required parameters.
  const nlohmann::json& gamma = j["plugins"][2];
  EXPECT_EQ(gamma["path"], "/plugins/gamma.so");
  EXPECT_EQ(gamma["error"], "undefined symbol: smc_plugin_abi");
  EXPECT_FALSE(gamma.contains("name"));
}

TEST(ReportPluginsJson, TheRealFolderListsEveryLibraryInIt) {
  const PluginSearchPath path = test::real_plugins();
  const std::vector<PluginListing> found = list_plugins(path);
  const nlohmann::json j = report::plugins_json(found, path);
  // Every *.so of the folder, each under its own path.
  std::size_t libraries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SMC_REAL_PLUGIN_DIR)) {
    if (entry.path().extension() != ".so") continue;
    ++libraries;
    bool listed = false;
    for (const nlohmann::json& p : j["plugins"]) {
      if (std::filesystem::path(p["path"].get<std::string>()).filename() ==
          entry.path().filename()) {
        listed = true;
        EXPECT_EQ(p["name"], entry.path().stem().string());
      }
    }
    EXPECT_TRUE(listed) << entry.path();
  }
  EXPECT_EQ(j["plugins"].size(), libraries);
  EXPECT_GE(libraries, 2u);  // aircraft_longitudinal and linear at least.
}

TEST(ReportPrintPlugins, TheTableShowsEveryEntryAndFolder) {
  std::ostringstream out;
  report::print_plugins(out, listing(), two_folders());
  const std::string text = out.str();
  EXPECT_TRUE(contains(text, "  /plugins\n")) << text;
  EXPECT_TRUE(contains(text, "  /more/plugins\n")) << text;
  EXPECT_TRUE(contains(text, "NAME")) << text;
  // One line per plugin, in order, with its fields in order (a broken one by its stem).
  std::istringstream lines(text);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) {
    for (const char* name : {"alpha ", "beta ", "gamma "}) {
      if (line.rfind(name, 0) == 0) rows.push_back(line);
    }
  }
  ASSERT_EQ(rows.size(), 3u) << text;
  EXPECT_EQ(rows[0].rfind("alpha", 0), 0u) << rows[0];
  EXPECT_LT(rows[0].find("1.2.3"), rows[0].find(" 4 "));
  EXPECT_LT(rows[0].find(" 4 "), rows[0].find(" 2 "));
  EXPECT_TRUE(contains(rows[0], "/plugins/alpha.so")) << rows[0];
  EXPECT_TRUE(contains(rows[1], "param")) << rows[1];  // Sized by its parameters.
  EXPECT_EQ(rows[2].rfind("gamma", 0), 0u) << rows[2];
  EXPECT_TRUE(contains(rows[2], "BROKEN")) << rows[2];
  EXPECT_TRUE(contains(rows[2], "undefined symbol: smc_plugin_abi")) << rows[2];
}

TEST(ReportPrintPlugins, AnEmptyListingSaysHowToAddOne) {
  std::ostringstream out;
  report::print_plugins(out, {}, two_folders());
  EXPECT_TRUE(contains(out.str(), "No plant plugins found")) << out.str();
  EXPECT_TRUE(contains(out.str(), "SMC_PLUGIN_PATH")) << out.str();
}

TEST(ReportCheckPlugin, ARealPluginPasses) {
  const PlantCheckReport report = report::check_plugin_ref("maglev", test::real_plugins());
  EXPECT_TRUE(report.passed());
  EXPECT_EQ(report.plant, "maglev");
  EXPECT_EQ(std::filesystem::canonical(report.path),
            std::filesystem::canonical(resolve_plugin("maglev", test::real_plugins())));
  EXPECT_FALSE(report.items.empty());
  const nlohmann::json j = nlohmann::json::parse(report::check_report_json(report).dump());
  EXPECT_EQ(j["plant"], "maglev");
  EXPECT_TRUE(j["passed"].get<bool>());
  EXPECT_EQ(j["path"], report.path.string());
  ASSERT_EQ(j["items"].size(), report.items.size());
  for (std::size_t i = 0; i < report.items.size(); ++i) {
    EXPECT_EQ(j["items"][i]["check"], report.items[i].check);
    EXPECT_EQ(j["items"][i]["detail"], report.items[i].detail);
    EXPECT_NE(j["items"][i]["level"], "failure");
  }
}

TEST(ReportCheckPlugin, AMissingPluginIsOneFailureNotAnException) {
  PlantCheckReport report;
  EXPECT_NO_THROW(report = report::check_plugin_ref("no_such_plant", test::real_plugins()));
  EXPECT_FALSE(report.passed());
  ASSERT_EQ(report.items.size(), 1u);
  EXPECT_EQ(report.items[0].level, PlantCheckItem::Level::kFailure);
  EXPECT_EQ(report.items[0].check, "load");
  EXPECT_TRUE(contains(report.items[0].detail, "no_such_plant")) << report.items[0].detail;
  const nlohmann::json j = report::check_report_json(report);
  EXPECT_FALSE(j["passed"].get<bool>());
  ASSERT_EQ(j["items"].size(), 1u);
  EXPECT_EQ(j["items"][0]["level"], "failure");
}

TEST(ReportCheckPlugin, ALibraryThatDoesNotLoadIsAFailedReport) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("smc_plugins_report_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path fake = dir / "fake.so";
  std::ofstream(fake) << "not a shared library\n";
  PlantCheckReport report;
  EXPECT_NO_THROW(report = report::check_plugin_ref(fake.string(), test::real_plugins()));
  EXPECT_FALSE(report.passed());
  bool failed = false;
  for (const PlantCheckItem& item : report.items) {
    failed = failed || item.level == PlantCheckItem::Level::kFailure;
  }
  EXPECT_TRUE(failed);
  EXPECT_FALSE(report::check_report_json(report)["passed"].get<bool>());
  std::filesystem::remove_all(dir);
}

}  // namespace report_plugins_report_test
}  // namespace
}  // namespace smc
