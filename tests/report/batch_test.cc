// batch.cc: the batch policy of `smc simulate` (batch.h) on the shipped examples with short
// runs: names are the files' stems, the overrides reach every run, the verdict is the worst of
// its runs, and the folder holds one run at its top or several in DIR/<name>/.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/compose/simulate_config.h>
#include <smc/report/batch.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "support/expect.h"
#include "support/real_plugins.h"

namespace smc {
namespace {
namespace report_batch_test {

namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const fs::path kAircraft = fs::path(SMC_PROJECT_DIR) / "plants/aircraft_longitudinal/examples";
const fs::path kMaglev = fs::path(SMC_PROJECT_DIR) / "plants/maglev/examples";

class ReportBatch : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("smc_batch_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  std::vector<report::BatchRun> batch(const std::vector<std::string>& files,
                                      std::vector<std::string> overrides = {}) {
    overrides.push_back("simulation.t_final=0.05");
    return report::prepare_batch(files, overrides, test::real_plugins());
  }

  struct Flown {
    report::BatchVerdict verdict;
    std::vector<std::string> names;  // In the order on_result saw them.
    std::vector<Verdict> verdicts;   // judge() of each, computed here.
  };
  Flown fly(const std::vector<report::BatchRun>& runs, const report::BatchOutput& output = {}) {
    Flown f;
    f.verdict = report::fly_batch(
        runs, output,
        [&](const report::BatchRun& run, const SimulationResult& result) {
          f.names.push_back(run.name);
          f.verdicts.push_back(compose::judge(run.job, result));
        },
        [](const std::string&) {});
    return f;
  }
  fs::path root_;
};

TEST_F(ReportBatch, EachRunIsNamedByItsFilesStem) {
  const std::vector<report::BatchRun> runs =
      batch({(kAircraft / "example2.toml").string(), (kMaglev / "hold.toml").string()});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].name, "example2");
  EXPECT_EQ(runs[1].name, "hold");
  EXPECT_EQ(runs[0].job.plant.info.name, "aircraft_longitudinal");
  EXPECT_EQ(runs[1].job.plant.info.name, "maglev");
}

TEST_F(ReportBatch, NoFileIsTheEmbeddedExample2) {
  const std::vector<report::BatchRun> runs = batch({});
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].name, "example2");
  EXPECT_EQ(runs[0].job.plant.info.name, "aircraft_longitudinal");
}

TEST_F(ReportBatch, TheOverridesReachEveryRun) {
  const std::vector<report::BatchRun> runs =
      batch({(kAircraft / "example2.toml").string(), (kAircraft / "example1.toml").string()},
            {"simulation.dt=0.002"});
  ASSERT_EQ(runs.size(), 2u);
  for (const report::BatchRun& run : runs) {
    EXPECT_EQ(run.job.options.t_final, 0.05) << run.name;
    EXPECT_EQ(run.job.options.dt, 0.002) << run.name;
  }
}

TEST_F(ReportBatch, TwoFilesOfOneStemAreRefused) {
  fs::create_directories(root_ / "other");
  fs::copy_file(kAircraft / "example2.toml", root_ / "other" / "example2.toml");
  const std::string message = test::message_of([&] {
    (void)batch({(kAircraft / "example2.toml").string(), (root_ / "other/example2.toml").string()});
  });
  EXPECT_TRUE(contains(message, "'example2'")) << message;
  EXPECT_TRUE(contains(message, "collide")) << message;
}

TEST_F(ReportBatch, TheFirstBadConfigurationStopsTheBatchBeforeAnythingFlies) {
  const fs::path bad = root_ / "bad.toml";
  std::ofstream(bad) << "[plant]\nplugin = \"aircraft_longitudinal\"\n[reaching]\nrhoo = 1.0\n";
  const std::string message = test::message_of([&] {
    (void)batch({(kAircraft / "example2.toml").string(), bad.string()});
  });
  EXPECT_TRUE(contains(message, bad.string() + ":4:")) << message;
  EXPECT_TRUE(contains(message, "rhoo")) << message;
  EXPECT_THROW((void)batch({bad.string()}), ConfigError);
}

TEST_F(ReportBatch, TheVerdictIsTheWorstOfItsRuns) {
  std::vector<report::BatchRun> runs = batch({(kAircraft / "example2.toml").string()});
  // The same run again, one that misses a requirement, one that diverges.
  runs.push_back(runs[0]);
  runs[1].name = "strict";
  runs[1].job.requirements.bounds = {parse_bound("max_abs_error.h <= 1e-12")};
  runs.push_back(runs[0]);
  runs[2].name = "diverging";
  runs[2].job.options.divergence_limit = 1e-6;
  // Alone, each run's verdict is its own.
  for (const report::BatchRun& run : runs) {
    const Flown alone = fly({run});
    ASSERT_EQ(alone.verdicts.size(), 1u);
    EXPECT_EQ(alone.verdict.all_completed, alone.verdicts[0].completed) << run.name;
    EXPECT_EQ(alone.verdict.all_passed, alone.verdicts[0].passed()) << run.name;
  }
  const Flown strict = fly({runs[1]});
  EXPECT_TRUE(strict.verdict.all_completed);
  EXPECT_FALSE(strict.verdict.all_passed);
  const Flown diverging = fly({runs[2]});
  EXPECT_FALSE(diverging.verdict.all_completed);
  EXPECT_FALSE(diverging.verdict.all_passed);
  // Together: a failed run does not stop the others, which fly in order.
  const Flown all = fly({runs[2], runs[0], runs[1]});
  EXPECT_EQ(all.names, (std::vector<std::string>{"diverging", "example2", "strict"}));
  EXPECT_FALSE(all.verdict.all_completed);
  EXPECT_FALSE(all.verdict.all_passed);
  EXPECT_TRUE(all.verdicts[1].completed);
  EXPECT_TRUE(all.verdicts[2].completed);
  const Flown completed = fly({runs[0], runs[1]});
  EXPECT_TRUE(completed.verdict.all_completed);
  EXPECT_FALSE(completed.verdict.all_passed);
}

TEST_F(ReportBatch, OneRunIsWrittenAtTheTopOfTheFolder) {
  const std::vector<report::BatchRun> runs = batch({(kAircraft / "example2.toml").string()});
  report::BatchOutput output;
  output.dir = root_ / "out";
  (void)fly(runs, output);
  EXPECT_TRUE(fs::is_regular_file(output.dir / "trajectory.csv"));
  EXPECT_TRUE(fs::is_regular_file(output.dir / "summary.json"));
  EXPECT_FALSE(fs::exists(output.dir / "example2"));
}

TEST_F(ReportBatch, SeveralRunsAreWrittenEachInItsOwnFolder) {
  const std::vector<report::BatchRun> runs =
      batch({(kAircraft / "example2.toml").string(), (kMaglev / "hold.toml").string()});
  report::BatchOutput output;
  output.dir = root_ / "out";
  const Flown f = fly(runs, output);
  EXPECT_EQ(f.names, (std::vector<std::string>{"example2", "hold"}));
  for (const char* name : {"example2", "hold"}) {
    EXPECT_TRUE(fs::is_regular_file(output.dir / name / "trajectory.csv")) << name;
    EXPECT_TRUE(fs::is_regular_file(output.dir / name / "summary.json")) << name;
  }
  EXPECT_FALSE(fs::exists(output.dir / "trajectory.csv"));
}

TEST_F(ReportBatch, ANonEmptyFolderIsRefusedBeforeAnyRunFlies) {
  const std::vector<report::BatchRun> runs = batch({(kAircraft / "example2.toml").string()});
  report::BatchOutput output;
  output.dir = root_ / "out";
  fs::create_directories(output.dir);
  std::ofstream(output.dir / "keep.txt") << "mine\n";
  int flown = 0;
  EXPECT_THROW((void)report::fly_batch(
                   runs, output, [&](const report::BatchRun&, const SimulationResult&) { ++flown; },
                   [](const std::string&) {}),
               Error);
  EXPECT_EQ(flown, 0);
  // Untouched: the user's file and nothing else.
  EXPECT_TRUE(fs::is_regular_file(output.dir / "keep.txt"));
  EXPECT_FALSE(fs::exists(output.dir / "trajectory.csv"));
  // With force, it is replaced whole.
  output.force = true;
  (void)fly(runs, output);
  EXPECT_TRUE(fs::is_regular_file(output.dir / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(output.dir / "keep.txt"));
}

TEST_F(ReportBatch, WithoutAFolderNothingIsWritten) {
  const std::vector<report::BatchRun> runs = batch({(kAircraft / "example2.toml").string()});
  const fs::path before = fs::current_path();
  fs::current_path(root_);
  const Flown f = fly(runs);
  fs::current_path(before);
  EXPECT_EQ(f.names.size(), 1u);
  EXPECT_TRUE(fs::is_empty(root_));
}

}  // namespace report_batch_test
}  // namespace
}  // namespace smc
