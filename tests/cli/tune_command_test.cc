// `smc tune` end to end: the folder it writes and what it says, a tuned.toml that
// `smc simulate` flies to the tuner's numbers, an infeasible specification, Ctrl-C.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <support/example2.h>
#include <support/noisy_double_integrator.h>
#include <support/run_command.h>
#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace smc {
namespace {
namespace tune_command_test {

using test::run_smc;
using test::sh;
using test::TempDir;
using ::testing::EndsWith;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

// Example 2 with the paper's requirements, tuned over (rho, delta) on two scenarios (at a 4 ms
// step: cheaper flights, the same questions).
std::string tuning(const std::string& extra = "", int global = 40, int local = 20) {
  return "title = \"tune test\"\n" + test::example2_at_4ms() + R"(
[tune]
)" + extra +
         "global_evaluations = " + std::to_string(global) +
         "\nlocal_evaluations = " + std::to_string(local) + R"(
[[tune.variables]]
key = "reaching.rho"
min = 0
max = 20
[[tune.variables]]
key = "smoothing.delta"
min = 0.05
max = 2
log = true
[[tune.scenarios]]
name = "nominal"
[[tune.scenarios]]
name = "dB25"
set = { "plant.params.dB_LO" = -0.25 }
)";
}

nlohmann::json read_json(const std::filesystem::path& file) {
  return nlohmann::json::parse(test::read_file(file));
}

TEST(TuneCommand, WritesATunedConfigurationThatSimulateFliesToTheTunersNumbers) {
  TempDir dir;
  const auto config = dir.write("tune.toml", tuning());
  const auto out = dir.path() / "out";
  const test::CommandResult r = run_smc("tune " + sh(config) + " --out " + sh(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("feasible on every scenario"));
  for (const char* file : {"tuned.toml", "tuning.json", "report.md", "convergence.png",
                           "scenarios/nominal/summary.json", "scenarios/dB25/tracking.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  const nlohmann::json tuning = read_json(out / "tuning.json");
  EXPECT_TRUE(tuning["complete"].get<bool>());
  EXPECT_TRUE(tuning["feasible"].get<bool>());
  EXPECT_EQ(tuning["history"].size(), tuning["evaluations"].get<std::size_t>());
  // tuned.toml is the nominal scenario: simulate flies it to the tuner's own metrics.
  const test::CommandResult sim = run_smc("simulate " + sh(out / "tuned.toml") + " --json");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const nlohmann::json summary = nlohmann::json::parse(sim.out);
  const nlohmann::json& nominal = tuning["best"]["scenarios"][0];
  ASSERT_EQ(nominal["name"], "nominal");
  EXPECT_EQ(summary["metrics"]["chatter"]["inputs"]["dE_cmd"]["total_variation_rate"].get<double>(),
            nominal["terms"]["chatter.inputs.dE_cmd.total_variation_rate"].get<double>());
  EXPECT_EQ(summary["metrics"]["max_abs_error"]["h"].get<double>(),
            nominal["constraints"]["max_abs_error.h <= 50"]["value"].get<double>());
  EXPECT_TRUE(summary["verdict"]["passed"].get<bool>());
  // The scenario folder holds the same flight.
  const nlohmann::json flown = read_json(out / "scenarios/nominal/summary.json");
  EXPECT_EQ(flown["metrics"]["max_abs_error"]["h"], summary["metrics"]["max_abs_error"]["h"]);
}

// What `diff start.toml tuned.toml` prints: hunk headers ("3c8", "0a1,5") and the lines of
// each side, CRs dropped.
struct Diff {
  std::vector<std::string> hunks, removed, added;
  std::vector<std::string> added_in_first_hunk;
};

Diff diff(const std::filesystem::path& a, const std::filesystem::path& b) {
  const test::CommandResult r = test::run_shell("diff " + sh(a) + " " + sh(b));
  EXPECT_EQ(r.exit_code, 1) << r.err;  // diff's "the files differ".
  Diff d;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("< ", 0) == 0) {
      d.removed.push_back(line.substr(2));
    } else if (line.rfind("> ", 0) == 0 || line == ">") {
      d.added.push_back(line.size() > 2 ? line.substr(2) : "");
      if (d.hunks.size() == 1) d.added_in_first_hunk.push_back(d.added.back());
    } else if (line != "---") {
      d.hunks.push_back(line);
    }
  }
  return d;
}

TEST(TuneCommand, DiffOfTheStartAndTunedTomlShowsOnlyTheTuningAndSimulateFliesIt) {
  TempDir dir;
  // The user's file, with CRLF line endings and comments, tuned with a --set; the starts (the
  // middles of the ranges) are not the file's values, so the tuned values differ from them.
  std::string text = "# my tuning\ntitle = \"tune test\"  # shown in reports\n" +
                     test::example2_at_4ms() +
                     "[tune]\nglobal_evaluations = 12\nlocal_evaluations = 6\n"
                     "[[tune.variables]]\nkey = \"reaching.rho\"\nmin = 0\nmax = 16\n"
                     "[[tune.variables]]\nkey = \"smoothing.delta\"\nmin = 0.05\nmax = 2\n"
                     "log = true\n";
  std::string crlf;
  for (const char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const auto config = dir.write("start.toml", crlf);
  const auto out = dir.path() / "out";
  const test::CommandResult r =
      run_smc("tune " + sh(config) + " --out " + sh(out) + " --set simulation.t_final=12");
  ASSERT_NE(r.exit_code, -1) << r.err;
  ASSERT_TRUE(std::filesystem::exists(out / "tuned.toml")) << r.err;
  const Diff d = diff(config, out / "tuned.toml");
  // Removed: the three lines of the values tuned or set, nothing else.
  std::vector<std::string> removed = d.removed;
  std::sort(removed.begin(), removed.end());
  EXPECT_EQ(removed, (std::vector<std::string>{"delta = 0.5", "rho = 10.0", "t_final = 15.0"}));
  // Added: the header (comments, then a blank line) in the first hunk, at the top, and the
  // three lines in their places, each with its note.
  ASSERT_FALSE(d.hunks.empty());
  EXPECT_THAT(d.hunks.front(), StartsWith("0a1,"));
  ASSERT_GE(d.added_in_first_hunk.size(), 2u);
  for (std::size_t i = 0; i + 1 < d.added_in_first_hunk.size(); ++i) {
    EXPECT_THAT(d.added_in_first_hunk[i], StartsWith("# "));
  }
  EXPECT_EQ(d.added_in_first_hunk.back(), "");
  EXPECT_EQ(d.hunks.size(), 4u);
  const nlohmann::json tuning = read_json(out / "tuning.json");
  std::vector<std::string> lines(d.added.begin() + d.added_in_first_hunk.size(), d.added.end());
  ASSERT_EQ(lines.size(), 3u);
  std::sort(lines.begin(), lines.end());
  EXPECT_THAT(lines[0], StartsWith("delta = "));
  EXPECT_THAT(lines[0], EndsWith("  # smoothing.delta tuned in [0.05, 2] (log scale), was 0.5"));
  EXPECT_THAT(lines[1], StartsWith("rho = "));
  EXPECT_THAT(lines[1], EndsWith("  # reaching.rho tuned in [0, 16], was 10.0"));
  EXPECT_EQ(lines[2], "t_final = 12  # from --set simulation.t_final=12, was 15.0");
  // The values written are the tuner's, to the last bit.
  EXPECT_EQ(std::stod(lines[0].substr(8)),
            tuning["best"]["values"]["smoothing.delta"].get<double>());
  EXPECT_EQ(std::stod(lines[1].substr(6)), tuning["best"]["values"]["reaching.rho"].get<double>());
  // And the file flies what the tuner flew (12 s, not the file's 15).
  const test::CommandResult sim = run_smc("simulate " + sh(out / "tuned.toml") + " --json");
  ASSERT_TRUE(sim.exit_code == 0 || sim.exit_code == 5) << sim.err;
  const nlohmann::json summary = nlohmann::json::parse(sim.out);
  const nlohmann::json& nominal = tuning["best"]["scenarios"][0];
  EXPECT_EQ(summary["metrics"]["max_abs_error"]["h"].get<double>(),
            nominal["constraints"]["max_abs_error.h <= 50"]["value"].get<double>());
}

TEST(TuneCommand, AnInfeasibleSpecificationReportsWhatBindsAndExitsNonZero) {
  TempDir dir;
  const auto config =
      dir.write("tune.toml", tuning("constraints = [\"max_abs_error.h <= 0.001\"]\n", 20, 10));
  const auto out = dir.path() / "out";
  const test::CommandResult r = run_smc("tune " + sh(config) + " --out " + sh(out));
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_THAT(r.err, HasSubstr("no feasible point found"));
  EXPECT_THAT(r.err, HasSubstr("max_abs_error.h <= 0.001"));
  const nlohmann::json tuning = read_json(out / "tuning.json");
  EXPECT_FALSE(tuning["feasible"].get<bool>());
  EXPECT_EQ(tuning["binding"]["constraint"], "max_abs_error.h <= 0.001");
  EXPECT_THAT(test::read_file(out / "report.md"), HasSubstr("no feasible point found"));
}

TEST(TuneCommand, CtrlCStopsTheSearchAndWritesTheBestSoFarMarkedIncomplete) {
  TempDir dir;
  const auto config = dir.write("tune.toml", tuning("", 100000, 100));
  const auto out = dir.path() / "out";
  // The shell starts smc in the background, interrupts it after 1.5 s and reports its status
  // and how long it took to stop.
  const std::string script =
      "'" + std::string(SMC_EXE) + "' tune " + sh(config) + " --out " + sh(out) + " >/dev/null 2>" +
      sh(dir.path() / "err") +
      " & pid=$!; sleep 1.5; kill -INT $pid; t0=$(date +%s%N); wait $pid; status=$?; "
      "t1=$(date +%s%N); echo $status $(( (t1 - t0) / 1000000 ))";
  FILE* pipe = ::popen(("sh -c " + sh(script)).c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  int status = -1;
  long ms = -1;
  ASSERT_EQ(std::fscanf(pipe, "%d %ld", &status, &ms), 2);
  ::pclose(pipe);
  EXPECT_EQ(status, 130) << test::read_file(dir.path() / "err");
  // The search itself stops before its next evaluation (Minimize.AStopFlagEndsTheRunWithTheBest
  // SoFar); what follows is writing the folder and its figures. Bounded here only against a hang:
  // times are for benchmarks, and this runs under sanitizers too.
  EXPECT_LT(ms, 60000);
  EXPECT_THAT(test::read_file(dir.path() / "err"), HasSubstr("interrupted"));
  const nlohmann::json tuning = read_json(out / "tuning.json");
  EXPECT_FALSE(tuning["complete"].get<bool>());
  EXPECT_GT(tuning["evaluations"].get<int>(), 1);
  EXPECT_EQ(tuning["history"].size(), tuning["evaluations"].get<std::size_t>());
  EXPECT_THAT(test::read_file(out / "tuned.toml"), HasSubstr("INCOMPLETE"));
  EXPECT_TRUE(std::filesystem::exists(out / "report.md"));
}

TEST(TuneCommand, ParetoTracesTheTradeOffOverTheErrorBound) {
  TempDir dir;
  const auto config = dir.write("tune.toml", tuning("", 20, 10));
  const auto out = dir.path() / "out";
  const test::CommandResult r =
      run_smc("tune " + sh(config) + " --out " + sh(out) + " --pareto 3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["pareto"]["points"].size(), 3u);
  EXPECT_EQ(j["pareto"]["metric"], "max_abs_error.h");
  // Bounds 25, 50, 75 ft; a feasible point's error is within its bound, and a looser bound
  // never costs more chatter (each tuning starts from the previous point).
  double previous = 1e300;
  for (std::size_t i = 0; i < 3; ++i) {
    const nlohmann::json& p = j["pareto"]["points"][i];
    EXPECT_DOUBLE_EQ(p["bound"].get<double>(), 25.0 * static_cast<double>(i + 1));
    if (p["feasible"].get<bool>()) {
      EXPECT_LE(p["achieved"].get<double>(), p["bound"].get<double>() * (1 + 1e-6));
      EXPECT_LE(p["objective"].get<double>(), previous);
      previous = p["objective"].get<double>();
    }
  }
  EXPECT_TRUE(std::filesystem::exists(out / "pareto.png"));
  const std::string csv = test::read_file(out / "pareto.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);  // Header and three points.
  // Without a tracking-error bound there is nothing to sweep: said before any search.
  const auto plain =
      dir.write("plain.toml", tuning("constraints = [\"state_deviation.u.max_abs <= 10\"]\n"));
  const test::CommandResult none = run_smc("tune " + sh(plain) + " --pareto 3");
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_THAT(none.err, HasSubstr("--pareto sweeps a bound on a tracking error"));
  EXPECT_THAT(none.err, Not(HasSubstr("evaluation")));
}

TEST(TuneCommand, TheValidationAndTheCliffsAreInTheConsoleTheReportAndTheJson) {
  TempDir dir;
  const auto config = dir.write("tune.toml", test::tuning(1, 20));
  const auto out = dir.path() / "out";
  const test::CommandResult r = run_smc("tune " + sh(config) + " --out " + sh(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = read_json(out / "tuning.json");
  const nlohmann::json& v = j["validation"]["scenarios"][0];
  const std::size_t passed = v["passed"].get<std::size_t>();
  ASSERT_EQ(v["flights"].get<std::size_t>(), 20U);
  const std::string row = "| nominal | 20 fresh | " + std::to_string(passed) + "/20 = ";
  const std::string report = test::read_file(out / "report.md");
  for (const std::string* text : {&r.out, &report}) {
    EXPECT_THAT(*text, HasSubstr("## Validation on fresh noise"));
    EXPECT_THAT(*text, HasSubstr(row));
    EXPECT_THAT(*text, HasSubstr("## Cliffs next to the optimum"));
  }
  // Tuned on one realization, this problem overfits it (TuneNoise): said on stderr, in the
  // report and in the JSON.
  ASSERT_LT(passed, 19U);
  const std::string warning = "tuned on 1 realization, passes 'nominal' on " +
                              std::to_string(passed) +
                              " of 20 fresh ones: overfit; raise noise_realizations";
  EXPECT_THAT(r.err, HasSubstr("smc: warning: " + warning));
  EXPECT_THAT(report, HasSubstr("**Warning**: " + warning));
  EXPECT_THAT(j["warnings"].dump(), HasSubstr(warning));
  // Every flip is flagged on the console: the bound is active at the optimum.
  ASSERT_FALSE(j["cliffs"]["flips"].empty());
  EXPECT_THAT(r.err, HasSubstr("smc: warning: no margin: '" + std::string(test::kBound) +
                               "' (on nominal)"));
  EXPECT_FALSE(j["binding"].is_null());
}

TEST(TuneCommand, AConfigurationWithoutTuneSaysWhatToAdd) {
  TempDir dir;
  const test::CommandResult r = run_smc("tune");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("no [tune] section: add [[tune.variables]]"));
}

}  // namespace tune_command_test
}  // namespace
}  // namespace smc
