// `smc simulate` and `smc reproduce` end to end: the output folder, its atomicity, the exit
// codes, and bad input that must write nothing.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <support/json_matrix.h>
#include <support/run_command.h>
#include <algorithm>
#include <cmath>
#include <fstream>

namespace smc {
namespace {
namespace simulate_command_test {

using test::run_smc;
using test::sh;
using test::TempDir;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kExamples = SMC_EXAMPLES_DIR;

bool is_png(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::string(magic + 1, 3) == "PNG";
}

// Entries of a folder (names), to check that nothing was left behind.
std::vector<std::string> entries(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Simulate, WritesTrajectorySummaryAndFigures) {
  TempDir tmp;
  const auto out = tmp.path() / "ex2";
  const auto r = run_smc("simulate " + sh(kExamples + "/example2.toml") + " --out " + sh(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("completed, settled"));
  // trajectory.csv: t, states, commanded inputs, s1..sm, ref_<output>, then actual inputs.
  std::ifstream csv(out / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "t,u,alpha,q,theta,h,dE,dTH,dTH_dot,dE_cmd,dTH_cmd,s1,s2,ref_h,actual_dE_cmd,"
            "actual_dTH_cmd");
  std::size_t rows = 0;
  std::string line;
  std::string last;
  while (std::getline(csv, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 15001u);  // 15 s at 1 ms, both ends.
  EXPECT_EQ(last.substr(0, 3), "15,");
  // summary.json
  const nlohmann::json s = nlohmann::json::parse(test::read_file(out / "summary.json"));
  EXPECT_TRUE(s["settled"].get<bool>());
  EXPECT_TRUE(s["verdict"]["passed"].get<bool>());
  EXPECT_EQ(s["units"]["states"]["h"], "ft");
  EXPECT_EQ(s["trajectory_columns"][0]["unit"], "s");
  EXPECT_LT(s["max_abs_error"]["h"].get<double>(), 50.0);
  EXPECT_TRUE(s.contains("reaching_time"));
  EXPECT_TRUE(s["chatter"]["inputs"].contains("dE_cmd"));
  EXPECT_TRUE(s["chatter"]["sliding"].contains("s2"));
  EXPECT_GT(s["saturation_fraction"]["dE_cmd"].get<double>(), 0.0);
  EXPECT_EQ(s["saturation_fraction"]["dTH_cmd"].get<double>(), 0.0);
  EXPECT_EQ(s["plant"]["name"], "aircraft_longitudinal");
  EXPECT_EQ(s["plant"]["parameters"]["elevator_max_deg"].get<double>(), 15.0);
  EXPECT_EQ(s["config"]["reaching"]["rho"].get<double>(), 10.0);
  EXPECT_EQ(s["controller"]["kind"], "designed");
  for (const char* png :
       {"commanded_inputs.png", "actual_inputs.png", "tracking.png", "states.png", "sliding.png"}) {
    EXPECT_TRUE(is_png(out / png)) << png;
  }
  // Nothing else was left beside the output folder (no staging folder).
  EXPECT_EQ(entries(tmp.path()), std::vector<std::string>{"ex2"});
}

TEST(Simulate, RefusesANonEmptyFolderWithoutForceAndLeavesItAlone) {
  TempDir tmp;
  const auto out = tmp.path() / "run";
  std::filesystem::create_directories(out);
  std::ofstream(out / "keep.txt") << "mine";
  const std::string args = "simulate " + sh(kExamples + "/example1.toml") + " --out " + sh(out);
  const auto refused = run_smc(args);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_THAT(refused.err, HasSubstr("is not empty; give --force"));
  EXPECT_EQ(entries(out), std::vector<std::string>{"keep.txt"});
  const auto forced = run_smc(args + " --force");
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_FALSE(std::filesystem::exists(out / "keep.txt"));
  EXPECT_TRUE(std::filesystem::exists(out / "summary.json"));
  EXPECT_EQ(entries(tmp.path()), std::vector<std::string>{"run"});
}

TEST(Simulate, BadInputGetsAClearErrorAndWritesNothing) {
  struct Case {
    std::string set;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"reaching.law=unit_vectr", "did you mean 'unit_vector'?"},
      {"smoothing.kind=tanhh", "available: none, saturation, tanh, unit_vector_delta"},
      {"'reaching.lambda=[-3.0, 0.5]'", "must be Hurwitz"},
      {"smoothing.delta=-1", "smoothing.delta: must be >= 0"},
      {"simulation.dt=0", "simulation.dt: must be > 0"},
      {"simulation.control_period=0.0005", "is smaller than dt"},
      {"reference.output=speed", "no state named 'speed'"},
  };
  for (const Case& c : cases) {
    TempDir tmp;
    const auto out = tmp.path() / "run";
    const auto r = run_smc("simulate " + sh(kExamples + "/example2.toml") + " --out " + sh(out) +
                           " --set " + c.set);
    EXPECT_EQ(r.exit_code, 1) << c.set;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.set;
    EXPECT_TRUE(r.out.empty()) << c.set;
    EXPECT_TRUE(entries(tmp.path()).empty()) << c.set << " left output behind";
  }
}

// A run option the core refuses is located at what gave it: the --set, or file:line:column.
TEST(Simulate, ARefusedRunOptionIsLocatedAtItsSetOrItsLine) {
  TempDir tmp;
  const auto set = run_smc("simulate " + sh(kExamples + "/example2.toml") + " --out " +
                           sh(tmp.path() / "a") + " --set simulation.dt=-1");
  EXPECT_EQ(set.exit_code, 1);
  EXPECT_THAT(set.err, HasSubstr("smc: error: --set simulation.dt=-1: simulation.dt: must be > 0 "
                                 "and finite, got -1; e.g. dt = 0.001\n"));
  // The example given a bad divergence_limit on the line after its [simulation].
  std::ifstream in(kExamples + "/example2.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t table = text.find("\n[simulation]\n");
  ASSERT_NE(table, std::string::npos);
  const std::size_t at = table + std::string("\n[simulation]\n").size();
  text.insert(at, "divergence_limit = -5\n");
  const int line = static_cast<int>(std::count(text.begin(), text.begin() + at, '\n')) + 1;
  const auto file = tmp.write("bad.toml", text);
  const auto bad = run_smc("simulate " + sh(file) + " --out " + sh(tmp.path() / "b"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.err, HasSubstr("smc: error: " + file.string() + ":" + std::to_string(line) +
                                 ":20: simulation.divergence_limit: must be > 0 and finite, got "
                                 "-5; e.g. divergence_limit = 1e6\n"));
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "a"));
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "b"));
}

TEST(Simulate, ForceNeverReplacesTheWorkingFolderOrOneThatHoldsIt) {
  TempDir tmp;
  const auto work = tmp.path() / "project" / "work";
  std::filesystem::create_directories(work);
  std::ofstream(tmp.path() / "project" / "keep.txt") << "mine";
  for (const std::string& out : {std::string(".."), std::string("."), sh(work)}) {
    const auto r = test::run_shell("cd " + sh(work) + " && '" + std::string(SMC_EXE) +
                                   "' simulate --out " + out + " --force");
    EXPECT_EQ(r.exit_code, 1) << out;
    EXPECT_THAT(r.err, HasSubstr("is the working folder or holds it")) << out;
  }
  EXPECT_TRUE(std::filesystem::is_directory(work));
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "project" / "keep.txt"));
}

TEST(Simulate, AnUnstableRunIsAResultWithItsOwnExitCode) {
  TempDir tmp;
  const auto out = tmp.path() / "run";
  const auto r = run_smc("simulate --out " + sh(out) + " --set simulation.divergence_limit=150");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_THAT(r.out, HasSubstr("DID NOT COMPLETE (diverged): state 'h' left +-150 at t = "));
  const nlohmann::json s = nlohmann::json::parse(test::read_file(out / "summary.json"));
  EXPECT_FALSE(s["settled"].get<bool>());
  EXPECT_FALSE(s["verdict"]["completed"].get<bool>());
  EXPECT_EQ(s["outcome"], "diverged");
  EXPECT_GT(s["t_end"].get<double>(), 2.0);
  EXPECT_LT(s["t_end"].get<double>(), 4.0);
}

TEST(Simulate, FixedGainsNeedEverySize) {
  const auto r = run_smc("simulate " + sh(kExamples + "/example2_printed.toml") +
                         " --set 'controller.F=[[1.0]]'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("controller.F: must be 2x1"));
}

TEST(Reproduce, PrintsEveryClaimAndWritesEveryCase) {
  TempDir tmp;
  const auto out = tmp.path() / "paper";
  const auto r = run_smc("reproduce --out " + sh(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* claim :
       {"sliding mode reached at about t = 0.75 s", "altitude error within 50 ft",
        "speed within +-10 ft/s", "B_LO -25% is handled", "B_LO -50% goes unstable",
        "elevator actuator 75% slower"}) {
    EXPECT_THAT(r.out, HasSubstr(claim));
  }
  EXPECT_THAT(r.out, HasSubstr("printed gains 55.02 ft"));
  EXPECT_THAT(r.err, Not(HasSubstr("reproduce ["))) << "a progress bar when not on a terminal";
  EXPECT_TRUE(std::filesystem::exists(out / "pairs" / "ex2_vs_printed" / "tracking.png"));
  const nlohmann::json j = nlohmann::json::parse(test::read_file(out / "claims.json"));
  EXPECT_EQ(j["claims"].size(), 12u);
  EXPECT_EQ(j["cases"].size(), 16u);
  EXPECT_TRUE(std::filesystem::exists(out / "ex2_printed" / "tracking.png"));
  EXPECT_THAT(test::read_file(out / "claims.md"), HasSubstr("| Ex. 2 | altitude error within"));
}

// The percentage a title must state for a parameter's change from its nominal value.
std::string percent(double change) {
  return std::to_string(static_cast<int>(std::lround(100.0 * std::abs(change)))) + "%";
}

TEST(Reproduce, EveryTitleMatchesItsParameters) {
  const auto r = run_smc("reproduce --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json cases = nlohmann::json::parse(r.out)["cases"];
  ASSERT_EQ(cases.size(), 16u);
  for (const auto& [id, c] : cases.items()) {
    const std::string title = c["title"].get<std::string>();
    const nlohmann::json& p = c["parameters"];
    const double dA = p["dA_LO"].get<double>();
    const double dB = p["dB_LO"].get<double>();
    const double bandwidth = p["elevator_bandwidth"].get<double>();  // Nominal: 20 rad/s.
    EXPECT_EQ(title.find("Thukral & Innocenti, Ex. "), 0u) << id << ": " << title;
    if (dA != 0.0) {
      EXPECT_THAT(title, HasSubstr("A_LO +" + percent(dA))) << id;
    } else {
      EXPECT_THAT(title, Not(HasSubstr("A_LO"))) << id;
    }
    if (dB != 0.0) {
      EXPECT_THAT(title, HasSubstr("B_LO -" + percent(dB))) << id;
    } else {
      EXPECT_THAT(title, Not(HasSubstr("B_LO"))) << id;
    }
    if (bandwidth != 20.0) {
      EXPECT_THAT(title, HasSubstr(percent(1.0 - bandwidth / 20.0) + " slower")) << id;
    } else {
      EXPECT_THAT(title, Not(HasSubstr("slower"))) << id << ": " << title;
    }
    EXPECT_EQ(title.find("printed") != std::string::npos,
              c["example"].get<std::string>().find("printed") != std::string::npos)
        << id << ": " << title;
  }
}

}  // namespace simulate_command_test
}  // namespace
}  // namespace smc
