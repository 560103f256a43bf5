// run_plot.cc: `smc plot` (run_plot.h) on runs written here from the shipped examples (short
// runs): the figures land in the run's folder or in `out`, only those asked for, every file it
// names exists and nothing else is left; each documented bad request is refused.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/compose/simulate_config.h>
#include <smc/output/run_plot.h>
#include <smc/report/run_files.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "support/expect.h"

namespace smc {
namespace {
namespace output_run_plot_test {

namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The files of `dir` (names), hidden ones included.
std::set<std::string> files_of(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

class OutputRunPlot : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("smc_run_plot_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // A run of `example` (a shipped configuration, with `overrides`) written into root_/name, without
  // its figures.
  fs::path run(const std::string& example, const std::string& name,
               std::vector<std::string> overrides = {}) {
    overrides.push_back("simulation.t_final=0.05");
    PluginSearchPath path;
    path.folders = {SMC_REAL_PLUGIN_DIR};
    const compose::Config c =
        compose::load_config((fs::path(SMC_PROJECT_DIR) / "plants" / example).string(), overrides);
    const compose::SimulationJob job = compose::prepare_simulation(c, path);
    const fs::path dir = root_ / name;
    fs::create_directories(dir);
    std::string note;
    const std::vector<std::string> figures =
        report::write_run(dir, job, compose::run_simulation(job), note);
    for (const std::string& f : figures) fs::remove(dir / f);
    return dir;
  }
  fs::path aircraft() { return run("aircraft_longitudinal/examples/example2.toml", "example2"); }

  fs::path root_;
};

TEST_F(OutputRunPlot, OneRunIsRedrawnInItsOwnFolder) {
  const fs::path dir = aircraft();
  const std::set<std::string> before = files_of(dir);
  ASSERT_TRUE(before.contains("trajectory.csv"));
  ASSERT_TRUE(before.contains("summary.json"));
  output::PlotRequest request;
  request.runs = {dir};
  std::string note;
  const std::vector<std::string> written = output::plot_runs(request, note);
  ASSERT_FALSE(written.empty()) << note;  // gnuplot is installed here.
  std::set<std::string> expected = before;
  for (const std::string& f : written) {
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
    EXPECT_GT(fs::file_size(dir / f), 0u) << f;
    EXPECT_EQ(fs::path(f).extension(), ".png") << f;
    expected.insert(f);
  }
  // example2 tracks h: the tracking figure among them.
  EXPECT_NE(std::find(written.begin(), written.end(), "tracking.png"), written.end());
  // Nothing else is left behind (no stage, no plot file).
  EXPECT_EQ(files_of(dir), expected);
}

TEST_F(OutputRunPlot, OnlyTheFiguresAskedForInTheFormatAskedFor) {
  const fs::path dir = aircraft();
  output::PlotRequest request;
  request.runs = {dir};
  request.out = root_ / "figures";
  request.format = "svg";
  request.figures = {"states", "sliding"};
  std::string note;
  const std::vector<std::string> written = output::plot_runs(request, note);
  EXPECT_EQ(std::set<std::string>(written.begin(), written.end()),
            (std::set<std::string>{"states.svg", "sliding.svg"}))
      << note;
  EXPECT_EQ(files_of(request.out), (std::set<std::string>{"states.svg", "sliding.svg"}));
}

TEST_F(OutputRunPlot, SignalsAreOneFigure) {
  const fs::path dir = aircraft();
  output::PlotRequest request;
  request.runs = {dir};
  request.out = root_ / "figures";
  request.signals = {"h", "q"};
  std::string note;
  const std::vector<std::string> written = output::plot_runs(request, note);
  EXPECT_EQ(written, std::vector<std::string>{"signals.png"}) << note;
  EXPECT_TRUE(fs::is_regular_file(request.out / "signals.png"));
  // An unknown signal is refused with the nearest column.
  request.signals = {"hh"};
  request.force = true;
  const std::string message = test::message_of([&] { (void)output::plot_runs(request, note); });
  EXPECT_TRUE(contains(message, "hh")) << message;
  EXPECT_TRUE(contains(message, "'h'") || contains(message, "\"h\"")) << message;
}

TEST_F(OutputRunPlot, SeveralRunsAreOverlaidIntoOut) {
  const fs::path a = aircraft();
  const fs::path b =
      run("aircraft_longitudinal/examples/example2.toml", "rho5", {"reaching.rho=5.0"});
  output::PlotRequest request;
  request.runs = {a, b};
  std::string note;
  // Not into one run's folder.
  EXPECT_THROW((void)output::plot_runs(request, note), Error);
  request.out = root_ / "overlay";
  request.figures = {"states"};
  const std::vector<std::string> written = output::plot_runs(request, note);
  EXPECT_EQ(written, std::vector<std::string>{"states.png"}) << note;
  EXPECT_TRUE(fs::is_regular_file(request.out / "states.png"));
  // One label per run, or none.
  request.labels = {"only one"};
  request.force = true;
  EXPECT_THROW((void)output::plot_runs(request, note), Error);
}

TEST_F(OutputRunPlot, RunsOfDifferentColumnsAreRefused) {
  const fs::path a = aircraft();
  const fs::path b = run("maglev/examples/hold.toml", "hold");
  output::PlotRequest request;
  request.runs = {a, b};
  request.out = root_ / "overlay";
  std::string note;
  const std::string message = test::message_of([&] { (void)output::plot_runs(request, note); });
  EXPECT_TRUE(contains(message, "columns")) << message;
  EXPECT_FALSE(fs::exists(request.out));  // Refused before anything was written.
}

TEST_F(OutputRunPlot, AFolderThatIsNotARunIsRefused) {
  std::string note;
  output::PlotRequest request;
  request.runs = {root_ / "missing"};
  EXPECT_THROW((void)output::plot_runs(request, note), Error);
  fs::create_directories(root_ / "empty");
  request.runs = {root_ / "empty"};
  EXPECT_TRUE(
      contains(test::message_of([&] { (void)output::plot_runs(request, note); }), "summary.json"));
  const fs::path half = aircraft();
  fs::remove(half / "trajectory.csv");
  request.runs = {half};
  EXPECT_TRUE(contains(test::message_of([&] { (void)output::plot_runs(request, note); }),
                       "trajectory.csv"));
  request.runs = {};
  EXPECT_THROW((void)output::plot_runs(request, note), Error);
}

TEST_F(OutputRunPlot, ABadFormatOrAFullOutIsRefusedAndLeftAlone) {
  const fs::path dir = aircraft();
  output::PlotRequest request;
  request.runs = {dir};
  request.format = "gif";
  std::string note;
  EXPECT_THROW((void)output::plot_runs(request, note), Error);
  request.format = "png";
  request.out = root_ / "full";
  fs::create_directories(request.out);
  std::ofstream(request.out / "keep.txt") << "mine\n";
  request.figures = {"states"};
  EXPECT_THROW((void)output::plot_runs(request, note), Error);
  EXPECT_EQ(files_of(request.out), std::set<std::string>{"keep.txt"});
  request.force = true;
  EXPECT_EQ(output::plot_runs(request, note), std::vector<std::string>{"states.png"});
  EXPECT_EQ(files_of(request.out), std::set<std::string>{"states.png"});
}

}  // namespace output_run_plot_test
}  // namespace
}  // namespace smc
