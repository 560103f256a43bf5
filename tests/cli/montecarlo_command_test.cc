// `smc montecarlo` end to end: the folder it writes, Ctrl-C then --resume to the same file as
// an uninterrupted run, no scatter for a key that does not matter, and bad options refused
// with the fix.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <support/run_command.h>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

namespace smc {
namespace {
namespace montecarlo_command_test {

using test::run_smc;
using test::sh;
using test::TempDir;
using ::testing::HasSubstr;

const std::string kExample =
    std::string(SMC_EXAMPLES_DIR) + "/montecarlo_example2.toml --set simulation.dt=0.004";

TEST(MonteCarloCommand, AnOutputFolderThatCannotBeMadeIsAnErrorNamingIt) {
  // /proc takes no new folder, not even from root.
  const test::CommandResult r = run_smc("montecarlo " + kExample + " --samples 3 --out /proc/x");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("cannot create the output folder '/proc/x'"));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("internal error")));
}

TEST(MonteCarloCommand, WritesTheReportAndTheSamplesAndResumesToTheSameFile) {
  TempDir dir;
  const auto whole = dir.path() / "whole";
  const test::CommandResult r =
      run_smc("montecarlo " + kExample + " --samples 150 --out " + sh(whole));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("150 of 150 samples"));
  EXPECT_THAT(r.out, HasSubstr("| max_abs_error.h <= 50 |"));
  for (const char* file : {"samples.csv", "report.md", "montecarlo.json", "run.json",
                           "histograms.png", "scatter.png"}) {
    EXPECT_TRUE(std::filesystem::exists(whole / file)) << file;
  }
  const nlohmann::json j = nlohmann::json::parse(test::read_file(whole / "montecarlo.json"));
  EXPECT_EQ(j["samples"], 150);
  // Interrupted after a moment, then resumed with the same command.
  const auto parts = dir.path() / "parts";
  const std::string command = "'" + std::string(SMC_EXE) + "' montecarlo " + kExample +
                              " --samples 150 --threads 1 --out " + sh(parts);
  // SIGINT once the first chunk of samples is in samples.csv (a header and 64 lines), so that
  // the handler is installed and the interrupt lands mid-run on a fast or a slow build.
  const std::string csv = sh(parts / "samples.csv");
  const std::string script = command + " >/dev/null 2>" + sh(dir.path() / "err") +
                             " & pid=$!; i=0; while [ $i -lt 600 ]" + " && ! { [ -f " + csv +
                             " ] && [ $(wc -l < " + csv + ") -gt 64 ]; }; do sleep 0.05;" +
                             " i=$((i+1)); done; kill -INT $pid; wait $pid; echo $?";
  FILE* pipe = ::popen(("sh -c " + sh(script)).c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  int status = -1;
  ASSERT_EQ(std::fscanf(pipe, "%d", &status), 1);
  ::pclose(pipe);
  if (status == 130) {
    EXPECT_THAT(test::read_file(dir.path() / "err"), HasSubstr("--resume"));
    EXPECT_FALSE(std::filesystem::exists(parts / "report.md"));
  } else {
    ASSERT_EQ(status, 0);  // A fast machine finished first: the resume has nothing to do.
  }
  const test::CommandResult resumed =
      run_smc("montecarlo " + kExample + " --samples 150 --out " + sh(parts) + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_TRUE(test::read_file(whole / "samples.csv") == test::read_file(parts / "samples.csv"));
  EXPECT_TRUE(test::read_file(whole / "report.md") == test::read_file(parts / "report.md"));
}

// x' = −0.5 x + u, u = −(x + w) with sensor noise w; the sampled key, a truth input limit
// that |u| never reaches, does not matter.
const char* kIgnoredKey = R"(
[plant]
plugin = "linear"
[plant.params]
A = [[-0.5]]
B = [[1.0]]
input_max = [1000.0]
[controller]
kind = "fixed"
L = [[-1.0]]
M = [[1.0]]
N = [[0.0]]
rho = 0.0
delta = 1.0
[simulation]
t_final = 4.0
dt = 0.01
[simulation.initial_state]
x1 = 1.0
[simulation.noise]
std = { x1 = 0.2 }
[montecarlo]
samples = 100
rank_by = "state_deviation.x1.iae"
metrics = ["state_deviation.x1.iae"]
[[montecarlo.parameters]]
key = "plant.params.input_max[0]"
distribution = "uniform"
min = 50.0
max = 100.0
)";

TEST(MonteCarloCommand, AKeyThatDoesNotMatterGetsNoDriverAndNoScatter) {
  TempDir dir;
  const auto config = dir.path() / "mc.toml";
  { std::ofstream(config) << kIgnoredKey; }
  // Its p-value is uniform: about 1 seed in 20 finds it significant by chance. The first seed
  // that does not is the case under test.
  for (int seed = 1; seed <= 10; ++seed) {
    const auto out = dir.path() / ("s" + std::to_string(seed));
    const test::CommandResult r = run_smc("montecarlo " + sh(config) + " --seed " +
                                          std::to_string(seed) + " --out " + sh(out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(test::read_file(out / "montecarlo.json"));
    const nlohmann::json& q = j["quantiles"]["state_deviation.x1.iae"];
    ASSERT_EQ(q["defined"], 100);
    if (!q["driver"].is_null()) {
      EXPECT_LT(q["driver_spearman"]["p_value"].get<double>(), 0.05);
      continue;
    }
    EXPECT_EQ(q["driver_verdict"], "no key is significant");
    EXPECT_THAT(r.out, HasSubstr("| no key is significant |"));
    EXPECT_FALSE(std::filesystem::exists(out / "scatter.png"));
    // The console names what was written, and says why the scatter was not.
    const std::size_t at = r.out.find("Written to");
    ASSERT_NE(at, std::string::npos) << r.out;
    const std::string written = r.out.substr(at);
    EXPECT_THAT(written, ::testing::Not(HasSubstr("scatter.png")));
    EXPECT_THAT(written, HasSubstr("report.md"));
    EXPECT_THAT(r.err, HasSubstr("scatter.png was not drawn: no key is significantly correlated"));
    return;
  }
  FAIL() << "the key that does not matter was significant on 10 seeds in a row";
}

TEST(MonteCarloCommand, BadOptionsAreRefusedWithTheFix) {
  TempDir dir;
  const test::CommandResult zero = run_smc("montecarlo " + kExample + " --samples 0");
  EXPECT_NE(zero.exit_code, 0);
  EXPECT_THAT(zero.err, HasSubstr("samples"));
  const test::CommandResult resume = run_smc("montecarlo " + kExample + " --resume");
  EXPECT_EQ(resume.exit_code, 1);
  EXPECT_THAT(resume.err, HasSubstr("give --out DIR"));
  const test::CommandResult nothing =
      run_smc("montecarlo " + kExample + " --samples 5 --resume --out " + sh(dir.path() / "x"));
  EXPECT_EQ(nothing.exit_code, 1);
  EXPECT_THAT(nothing.err, HasSubstr("holds no interrupted run"));
  const test::CommandResult none =
      run_smc("montecarlo " + std::string(SMC_EXAMPLES_DIR) + "/example2.toml");
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_THAT(none.err, HasSubstr("no [montecarlo] section"));
}

}  // namespace montecarlo_command_test
}  // namespace
}  // namespace smc
