// Regression cases of the fuzzing findings: hostile text never reaches gnuplot as code, broken
// libraries and endless files are refused before they are read whole, huge runs are refused
// before anything is allocated, overflowing runs end as diverged, and bad values are refused
// at the key that gave them.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <support/run_command.h>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

namespace smc {
namespace {
namespace hostile_input_test {

namespace fs = std::filesystem;
using test::run_smc;
using test::sh;
using test::TempDir;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kExamples = SMC_EXAMPLES_DIR;
const std::string kExample2 = kExamples + "/example2.toml";
const fs::path kFixtures = SMC_FIXTURE_PLUGIN_DIR;

// Every file whose name starts with "pwned", anywhere below `dir`.
std::vector<std::string> pwned_files(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().filename().string().rfind("pwned", 0) == 0) found.push_back(e.path().string());
  }
  return found;
}

// Example 2 with the body of section [name] replaced, written into `dir`.
fs::path example2_with(const TempDir& dir, const std::string& name, const std::string& body) {
  std::string text = test::read_file(kExample2);
  const std::size_t begin = text.find("[" + name + "]");
  const std::size_t end = text.find("\n[", begin + 1);
  text = text.substr(0, begin) + "[" + name + "]\n" + body + "\n" +
         (end == std::string::npos ? std::string() : text.substr(end + 1));
  const fs::path file = dir.path() / (name + "_" + std::to_string(text.size()) + ".toml");
  std::ofstream(file) << text;
  return file;
}

// Runs smc with `dir` as the working directory.
test::CommandResult run_in(const fs::path& dir, const std::string& args,
                           const std::string& env = "") {
  return run_smc(args, "-C " + sh(dir) + " " + env);
}

// --- gnuplot receives text as data -----------------------------------------------------------

const std::vector<std::string>& hostile_titles() {
  static const std::vector<std::string> titles = {
      "x\nsystem \"touch pwned_newline\"\n#",
      "x\" . system(\"touch pwned_dq\") . \"",
      "x' . system('touch pwned_sq') . '",
      "`touch pwned_backquote`",
      "@a system \"touch pwned_macro\"",
      "$(touch pwned_dollar) ${HOME} \\\\ \\\" \\",
      "x\\\"\nsystem \"touch pwned_escaped\"\n",
      std::string(5000, 'T') + "\nsystem \"touch pwned_long\"",
  };
  return titles;
}

TEST(HostileInput, TitleIsDataNotGnuplotCode) {
  for (const std::string& title : hostile_titles()) {
    TempDir tmp;
    std::ofstream(tmp.path() / "title.toml")
        << "title = " << nlohmann::json(title).dump() << "\n";  // A JSON string is a TOML one.
    const auto r =
        run_in(tmp.path(), "simulate " + sh(kExample2) + " --set simulation.t_final=1 --out o3");
    // `--set title=...` would do as well; a file carries any byte.
    const auto r2 = run_in(tmp.path(), "simulate " + sh(kExample2) +
                                           " --set simulation.t_final=1 --out o4 --set " +
                                           sh("title=" + nlohmann::json(title).dump()));
    // A 1 s run of the 15 s climb completes without settling: exit status 5.
    EXPECT_EQ(r.exit_code, 5) << r.err;
    ASSERT_EQ(r2.exit_code, 5) << r2.err;
    EXPECT_EQ(pwned_files(tmp.path()), std::vector<std::string>{}) << title;
    for (const char* png : {"tracking.png", "states.png", "sliding.png", "commanded_inputs.png",
                            "actual_inputs.png"}) {
      EXPECT_TRUE(fs::exists(tmp.path() / "o4" / png)) << png << " for title " << title;
    }
    EXPECT_THAT(r2.err, Not(HasSubstr("warning"))) << r2.err;
  }
}

TEST(HostileInput, NamesUnitsAndPathsAreDataNotGnuplotCode) {
  TempDir tmp;
  // A plant whose state and input names and units are gnuplot and shell syntax.
  std::ofstream(tmp.path() / "hostile.toml")
      << "title = \"names\"\n"
      << "[plant]\nplugin = " << nlohmann::json((kFixtures / "hostile_names.so").string())
      << "\n[controller]\nkind = \"fixed\"\n"
      << "L = [[-1.0, -1.0]]\nM = [[1.0, 1.0]]\n"
      << "N = [[-1.0, -1.0]]\nrho = 0.5\ndelta = 0.1\n"
      << "[simulation]\nt_final = 1.0\n";
  // ... written into a folder whose name is shell syntax too.
  const std::string out = "o'$(touch pwned_out)`touch pwned_out2`\"; \\ @x";
  const auto r = run_in(tmp.path(), "simulate hostile.toml --out " + sh(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(pwned_files(tmp.path()), std::vector<std::string>{});
  for (const char* png :
       {"states.png", "sliding.png", "commanded_inputs.png", "actual_inputs.png"}) {
    EXPECT_TRUE(fs::exists(tmp.path() / out / png)) << png;
  }
  // The CSV header keeps each name in one column (RFC 4180 quoting).
  std::ifstream csv(tmp.path() / out / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("\"x\"\"; system \"\"touch pwned_state\"\"; #\""));
}

TEST(HostileInput, PlantNamesWithControlCharactersAreRefused) {
  TempDir tmp;
  const auto r = run_smc(
      "design --set plant.plugin=linear --set 'plant.params.A=[[0.0]]' "
      "--set 'plant.params.B=[[1.0]]' "
      "--set 'plant.params.state_names=[\"a\\nsystem\"]' "
      "--set 'plant.params.input_names=[\"u\"]'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("control character"));
}

// A figure gnuplot cannot draw is left out with a warning; the run's data stay.
TEST(HostileInput, AFailedFigureKeepsTheRun) {
  TempDir tmp;
  fs::create_directory(tmp.path() / "bin");
  const fs::path fake = tmp.path() / "bin" / "gnuplot";
  std::ofstream(fake) << "#!/bin/sh\necho 'line 3: all points y value undefined!' >&2\nexit 1\n";
  fs::permissions(fake, fs::perms::owner_all);
  const auto r = run_smc(
      "simulate " + sh(kExample2) + " --set simulation.t_final=1 --out " + sh(tmp.path() / "run"),
      "PATH=" + sh(tmp.path() / "bin") + ":/usr/bin:/bin");
  ASSERT_EQ(r.exit_code, 5) << r.err;  // Completed, not settled after 1 s.
  EXPECT_THAT(r.err, HasSubstr("tracking.png was not drawn: line 3: all points"));
  EXPECT_THAT(r.err, HasSubstr("states.png was not drawn"));
  EXPECT_TRUE(fs::exists(tmp.path() / "run" / "trajectory.csv"));
  const auto summary = nlohmann::json::parse(test::read_file(tmp.path() / "run" / "summary.json"));
  EXPECT_TRUE(summary["figures"].empty());
  EXPECT_THAT(summary["figures_note"].get<std::string>(), HasSubstr("tracking.png"));
  EXPECT_FALSE(fs::exists(tmp.path() / "run" / "tracking.png"));
}

TEST(HostileInput, TinyReferenceStillDrawsEveryFigure) {
  TempDir tmp;
  const fs::path config = example2_with(tmp, "reference",
                                        "output = \"h\"\nkind = \"step\"\n"
                                        "value = 1e-300\n");
  const auto r = run_smc("simulate " + sh(config) + " --set simulation.t_final=1 --out " +
                         sh(tmp.path() / "run"));
  ASSERT_EQ(r.exit_code, 5) << r.err;  // Completed, not settled after 1 s.
  EXPECT_THAT(r.err, Not(HasSubstr("not drawn"))) << r.err;
  EXPECT_TRUE(fs::exists(tmp.path() / "run" / "tracking.png")) << r.err;
}

// --- Files that are not what they claim ------------------------------------------------------

TEST(HostileInput, TruncatedPluginIsRefusedCleanly) {
  for (const char* command : {"design", "simulate"}) {
    const auto r = run_smc(std::string(command) + " " + sh(kExample2) +
                           " --set plant.plugin=" + sh(kFixtures / "truncated.so"));
    EXPECT_EQ(r.exit_code, 1) << command << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("plant.plugin"));
    EXPECT_THAT(r.err, HasSubstr("not a complete shared library"));
    EXPECT_THAT(r.err, HasSubstr("truncated"));
  }
  const auto list = run_smc("plugins --check " + sh(kFixtures / "truncated.so"));
  EXPECT_EQ(list.exit_code, 1);
  EXPECT_THAT(list.out + list.err, HasSubstr("truncated"));
}

TEST(HostileInput, ConfigurationMustBeARegularFileOfBoundedSize) {
  const auto start = std::chrono::steady_clock::now();
  const auto zero = run_smc("design /dev/zero");
  EXPECT_EQ(zero.exit_code, 1);
  EXPECT_THAT(zero.err, HasSubstr("'/dev/zero' is not a regular file"));
  TempDir tmp;
  ASSERT_EQ(::mkfifo((tmp.path() / "fifo.toml").c_str(), 0600), 0);
  const auto fifo = run_smc("simulate " + sh(tmp.path() / "fifo.toml"));
  EXPECT_EQ(fifo.exit_code, 1);
  EXPECT_THAT(fifo.err, HasSubstr("not a regular file"));
  const auto folder = run_smc("design " + sh(tmp.path()));
  EXPECT_EQ(folder.exit_code, 1);
  EXPECT_THAT(folder.err, HasSubstr("not a regular file"));
  {
    std::ofstream big(tmp.path() / "big.toml");
    const std::string line = "# " + std::string(1022, 'x') + "\n";
    for (int i = 0; i < 17 * 1024; ++i) big << line;
  }
  const auto big = run_smc("design " + sh(tmp.path() / "big.toml"));
  EXPECT_EQ(big.exit_code, 1);
  EXPECT_THAT(big.err, HasSubstr("at most 16777216 bytes"));
  // None of them was read to its end (/dev/zero has none, the FIFO has no writer).
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
}

// --- Runs too large to hold --------------------------------------------------------------------

TEST(HostileInput, StepAndMemoryLimitsAreCheckedBeforeAnything) {
  for (const char* command : {"design", "simulate"}) {
    const auto r = run_smc(std::string(command) + " " + sh(kExample2) +
                           " --set simulation.t_final=1e9 --set simulation.dt=1e-9");
    EXPECT_EQ(r.exit_code, 1) << command << ": " << r.err;
    EXPECT_THAT(r.err,
                HasSubstr("is 1e+18 steps of dt = 1e-09, more than simulation.max_steps = 1e+07"));
    EXPECT_THAT(r.err, HasSubstr("use a larger dt"));
    EXPECT_THAT(r.err, Not(HasSubstr("internal error")));
  }
  const auto slow = run_smc("simulate " + sh(kExample2) + " --set simulation.dt=1e-7");
  EXPECT_EQ(slow.exit_code, 1);
  EXPECT_THAT(slow.err, HasSubstr("max_steps"));
  // Within the step limit but too much to log: the fix is output_every.
  const auto log = run_smc("simulate " + sh(kExample2) +
                           " --set simulation.t_final=100 --set simulation.dt=1e-5"
                           " --set simulation.max_memory_mb=50");
  EXPECT_EQ(log.exit_code, 1);
  EXPECT_THAT(log.err, HasSubstr("simulation.output_every ="));
  EXPECT_THAT(log.err, HasSubstr("more than max_memory_mb = 50"));
  // Raising the limit explicitly is allowed.
  const auto raised = run_smc("design " + sh(kExample2) +
                              " --set simulation.t_final=100 --set simulation.dt=1e-6"
                              " --set simulation.max_steps=1e8 --set simulation.output_every=1000"
                              " --set simulation.max_memory_mb=8000");
  EXPECT_EQ(raised.exit_code, 0) << raised.err;
}

// --- Overflow is divergence, not null ----------------------------------------------------------

// The metrics without those that are null by definition when undefined: reaching_time (never
// reached), and each tracked output's overshoot and settling_time, which a run that did not
// complete has none of (`completed` false: they must be null, and are removed).
nlohmann::json without_undefined(nlohmann::json metrics, bool completed) {
  metrics.erase("reaching_time");
  for (auto& [name, e] : metrics["tracking"].items()) {
    for (const char* key : {"overshoot", "settling_time"}) {
      if (!completed) {
        EXPECT_TRUE(e[key].is_null()) << name << "." << key;
      }
      if (e[key].is_null()) e.erase(key);
    }
  }
  return metrics;
}

void expect_diverged_without_null(const fs::path& config, const std::string& sets,
                                  const std::string& quantity) {
  const auto r = run_smc("simulate " + sh(config) + " --set simulation.t_final=2 --json " + sets);
  EXPECT_EQ(r.exit_code, 4) << sets << ": " << r.err;
  const auto j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.out;
  EXPECT_EQ(j["outcome"], "diverged") << sets;
  EXPECT_THAT(j["message"].get<std::string>(), HasSubstr(quantity)) << sets;
  EXPECT_THAT(j["message"].get<std::string>(), HasSubstr("at t = ")) << sets;
  // No metric is null but those undefined by definition.
  const nlohmann::json metrics = without_undefined(j["metrics"], false);
  EXPECT_THAT(metrics.dump(), Not(HasSubstr("null"))) << sets << ": " << metrics.dump();
}

TEST(HostileInput, OverflowingRunsEndAsDiverged) {
  TempDir tmp;
  // ρ = 1e15 is the largest gain a configuration accepts (larger ones are refused at the key).
  expect_diverged_without_null(kExample2, "--set reaching.rho=1e15", "");
  // The largest gains a configuration accepts drive the plant out of bounds: diverged too.
  expect_diverged_without_null(
      example2_with(tmp, "reaching", "law = \"super_twisting\"\nk1 = 1e15\nk2 = 1e15\n"), "", "");
}

TEST(HostileInput, TinySmoothingWidthGivesFiniteMetrics) {
  const auto r = run_smc("simulate " + sh(kExample2) +
                         " --set simulation.t_final=2 --json --set smoothing.delta=1e-308");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 4 || r.exit_code == 5) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_THAT(without_undefined(j["metrics"], j["outcome"] == "completed").dump(),
              Not(HasSubstr("null")));
}

// --- Bad values are refused at their key -------------------------------------------------------

void expect_refused_at(const fs::path& config, const std::string& sets, const std::string& key) {
  const auto r = run_smc("design " + sh(config) + " " + sets);
  EXPECT_EQ(r.exit_code, 1) << sets << ": " << r.err;
  EXPECT_THAT(r.err, HasSubstr(key)) << sets;
  EXPECT_THAT(r.err, Not(HasSubstr("internal error"))) << sets;
  // Numbers in messages have at most 6 significant digits (no std::to_string(double)).
  EXPECT_THAT(r.err, Not(::testing::ContainsRegex("[0-9]{8,}\\.[0-9]|[0-9]\\.[0-9]{7,}"))) << r.err;
}

TEST(HostileInput, HugeValuesAreRefusedAtTheirKey) {
  TempDir tmp;
  expect_refused_at(kExample2, "--set 'reaching.lambda=[[-1.0, 1e300], [0.0, -1.0]]'",
                    "reaching.lambda");
  expect_refused_at(example2_with(tmp, "reaching", "law = \"exponential\"\nk = 1.0\nq = 1e308\n"),
                    "", "reaching.q");
  expect_refused_at(kExample2, "--set uncertainty.w_max=1e308", "uncertainty.w_max");
  expect_refused_at(
      example2_with(tmp, "reaching", "law = \"super_twisting\"\nk1 = 1e308\nk2 = 1\n"), "",
      "reaching.k1");
  expect_refused_at(kExample2, "--set smoothing.delta=1e300", "smoothing.delta");
}

// --- a bad value is named as the user wrote it, where the user wrote it -------------------------

// "file:line:column" of the first `value_start` after `anchor` in `file`, counted here from the
// text (lines and columns from 1), independently of the TOML parser.
std::string place_of(const fs::path& file, const std::string& anchor,
                     const std::string& value_start) {
  const std::string text = test::read_file(file);
  const std::size_t at = text.find(value_start, text.find(anchor));
  const std::size_t line =
      1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + at, '\n'));
  const std::size_t line_begin = text.rfind('\n', at) + 1;  // npos + 1 = 0 on the first line.
  return file.string() + ":" + std::to_string(line) + ":" + std::to_string(at - line_begin + 1);
}

// The one error line of a refused `smc simulate ARGS`.
std::string refusal(const std::string& args) {
  const test::CommandResult r = run_smc("simulate " + args);
  EXPECT_EQ(r.exit_code, 1) << args << ": " << r.err;
  EXPECT_THAT(r.err, Not(HasSubstr("string list"))) << args;
  return r.err;
}

TEST(HostileInput, AValueOfTheWrongKindIsNamedAsWritten) {
  // Each value became a string; the message says what it was.
  EXPECT_THAT(refusal("--set reaching.rho=abc"),
              HasSubstr("--set reaching.rho=abc: reaching.rho: parameter 'rho' of 'unit_vector' "
                        "must be a scalar, got the word 'abc'"));
  EXPECT_THAT(refusal("--set reaching.rho="),
              HasSubstr("--set reaching.rho=: reaching.rho: parameter 'rho' of 'unit_vector' "
                        "must be a scalar, got nothing (there is no value after '=')"));
  EXPECT_THAT(refusal("--set smoothing.delta=1e400"),
              HasSubstr("--set smoothing.delta=1e400: smoothing.delta: parameter 'delta' of "
                        "'unit_vector_delta' must be a scalar, got '1e400', a number that "
                        "overflows a double"));
  EXPECT_THAT(refusal("--set 'reaching.lambda=[-1.0, -2.0'"),
              HasSubstr("got '[-1.0, -2.0', a list that is not valid TOML"));
  EXPECT_THAT(refusal("--set simulation.t_final=abc"),
              HasSubstr("simulation.t_final: must be a number, got the word 'abc'"));
  // A quoted number in a file, at its line and column.
  TempDir tmp;
  const fs::path quoted = example2_with(tmp, "reaching", "lambda = [-3.0, -3.0]\nrho = \"1.0\"");
  EXPECT_THAT(refusal(sh(quoted)),
              HasSubstr(place_of(quoted, "rho =", "\"1.0\"") +
                        ": reaching.rho: parameter 'rho' of 'unit_vector' must be a scalar, got "
                        "the quoted string \"1.0\" (a number is written without quotes: 1.0)"));
  // An element set on its own is blamed on its --set, not on the file's line of the array.
  EXPECT_THAT(refusal("--set 'reaching.lambda[1]=abc'"),
              HasSubstr("--set reaching.lambda[1]=abc: reaching.lambda: entry 2 is the string "
                        "\"abc\" among numbers"));
}

TEST(HostileInput, APlantsRefusalNamesTheSetOrTheLineThatGaveTheValue) {
  const std::string step = std::string(SMC_PLANTS_DIR) + "/maglev/examples/step.toml";
  EXPECT_THAT(refusal(sh(step) + " --set plant.params.mass=-1"),
              HasSubstr("smc: error: --set plant.params.mass=-1: plant.params.mass: plant "
                        "'maglev'"));
  EXPECT_THAT(refusal(sh(step) + " --set plant.params.mass=-1"),
              HasSubstr("the ball mass must be > 0"));
  // In the file: the line and column of the value.
  TempDir tmp;
  std::string text = test::read_file(step);
  text.replace(text.find("[plant.trim]"), 0, "[plant.params]\ndamping = 0.0\nmass = -1.0\n");
  const fs::path file = tmp.path() / "negative_mass.toml";
  std::ofstream(file) << text;
  EXPECT_THAT(refusal(sh(file)), HasSubstr("smc: error: " + place_of(file, "mass = -1.0", "-1.0") +
                                           ": plant.params.mass: plant 'maglev'"));
  // The truth is located the same way.
  EXPECT_THAT(refusal(sh(step) + " --set plant.truth.k=-2"),
              HasSubstr("smc: error: --set plant.truth.k=-2: plant.truth.k: the truth refuses "
                        "it"));
}

TEST(HostileInput, ACheckAgainstASetKeyNamesTheSet) {
  // t_final = 15 is in the file, dt comes from --set: the --set is what to change.
  EXPECT_THAT(refusal("--set simulation.dt=0.0007"),
              HasSubstr("smc: error: --set simulation.dt=0.0007: simulation.t_final: 15 is not "
                        "a whole number of steps dt = 0.0007"));
  // Set the other way round, the --set of t_final is named.
  EXPECT_THAT(refusal("--set simulation.t_final=15.00035"),
              HasSubstr("smc: error: --set simulation.t_final=15.00035: simulation.t_final:"));
}

TEST(HostileInput, CountsAreSingularOrPluralAndAListIsShownAsAList) {
  // The maglev has one input, so one sliding variable.
  const std::string step = std::string(SMC_PLANTS_DIR) + "/maglev/examples/step.toml";
  const std::string unit_vector =
      " --set reaching.law=unit_vector --unset reaching.k --unset reaching.q --set reaching.rho=1";
  EXPECT_THAT(refusal(sh(step) + unit_vector + " --set 'reaching.lambda=[-5.0, -5.0]'"),
              HasSubstr("reaching.lambda: must have 1 entry (one per sliding variable) or be a "
                        "1x1 matrix; got a list of 2 numbers"));
  EXPECT_THAT(refusal(sh(step) + unit_vector + " --set 'reaching.lambda=[[-5.0, 0.0]]'"),
              HasSubstr("got a 1x2 matrix"));
  EXPECT_THAT(refusal(sh(step) + " --set 'simulation.noise.std=[0.1]'"),
              HasSubstr("simulation.noise.std: has 1 entry for 2 states"));
}

}  // namespace hostile_input_test
}  // namespace
}  // namespace smc
