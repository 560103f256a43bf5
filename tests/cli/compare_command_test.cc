// `smc compare` end to end: the table on stdout, the files it writes, a row that `smc simulate`
// flies to the same numbers from the row's own overrides, and a bad grid refused by name.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <support/example2.h>
#include <support/run_command.h>
#include <algorithm>
#include <nlohmann/json.hpp>

namespace smc {
namespace {
namespace compare_command_test {

using test::run_smc;
using test::sh;
using test::TempDir;
using ::testing::HasSubstr;

// Two laws on two scenarios of the aircraft at a 4 ms step.
const std::string kGrid =
    "title = \"compare test\"\n" + test::example2_at_4ms(R"(["max_abs_error.h <= 50"])") + R"(
[compare]
rank_by = "chatter.inputs.dE_cmd.total_variation_rate"
[[compare.reaching]]
name = "paper"
[[compare.reaching]]
name = "super_twisting"
unset = ["reaching"]
set = { reaching = { law = "super_twisting", k1 = 10.0, k2 = 10.0 } }
[[compare.scenario]]
name = "nominal"
[[compare.scenario]]
name = "dB25"
set = { "plant.params.dB_LO" = -0.25 }
)";

TEST(CompareCommand, WritesTheTableAndFiguresAndEachRowIsWhatSimulateFlies) {
  TempDir dir;
  const auto grid = dir.write("grid.toml", kGrid);
  const auto out = dir.path() / "out";
  const test::CommandResult r = run_smc("compare " + sh(grid) + " --out " + sh(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| paper | dB25 |"));
  EXPECT_THAT(r.out, HasSubstr("## Ranking by chatter.inputs.dE_cmd.total_variation_rate"));
  for (const char* file :
       {"compare.md", "compare.csv", "compare.json", "ranking.png", "heatmap.png",
        "scenarios/nominal/tracking.png", "scenarios/dB25/commanded_inputs.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  const nlohmann::json j = nlohmann::json::parse(test::read_file(out / "compare.json"));
  ASSERT_EQ(j["rows"].size(), 4u);
  // Five lines: the header and one per row.
  const std::string csv = test::read_file(out / "compare.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  // The super-twisting row on dB25, flown alone from its recorded overrides.
  const nlohmann::json& row = j["rows"][3];
  ASSERT_EQ(row["variant"], "super_twisting");
  ASSERT_EQ(row["scenario"], "dB25");
  std::string args = "simulate " + sh(grid) + " --json";
  for (const auto& key : row["unset"]) args += " --unset " + sh(key.get<std::string>());
  for (const auto& set : row["set"]) args += " --set " + sh(set.get<std::string>());
  const test::CommandResult sim = run_smc(args);
  ASSERT_LE(sim.exit_code, 5) << sim.err;
  const nlohmann::json summary = nlohmann::json::parse(sim.out);
  EXPECT_EQ(summary["metrics"].dump(), row["metrics"].dump());
  EXPECT_EQ(summary["verdict"].dump(), row["verdict"].dump());
}

TEST(CompareCommand, ABadGridIsRefusedByNameBeforeAnythingFlies) {
  TempDir dir;
  std::string text = kGrid;
  text.replace(text.find("k2 = 10.0"), 9, "k3 = 10.0");
  const auto grid = dir.write("grid.toml", text);
  const test::CommandResult r = run_smc("compare " + sh(grid) + " --out " + sh(dir.path() / "o"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("variant 'super_twisting' on scenario 'nominal'"));
  EXPECT_THAT(r.err, HasSubstr("unknown key 'k3'"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "o"));
  const test::CommandResult none = run_smc("compare");
  EXPECT_NE(none.exit_code, 0);
  EXPECT_THAT(none.err, HasSubstr("grid"));
}

}  // namespace compare_command_test
}  // namespace
}  // namespace smc
