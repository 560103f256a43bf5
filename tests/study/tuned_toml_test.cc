// tuned.toml (report::tuned_toml): the user's own text with only what smc tune changed edited
// in, which the project's reader reads back as exactly the configuration the tuner chose.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <smc/compose/config.h>
#include <smc/compose/simulate_config.h>
#include <smc/compose/tune_run.h>
#include <smc/report/tune_files.h>
#include <smc/report/tune_report.h>
#include <smc/report/tuned_toml.h>

#include "support/real_plugins.h"

namespace smc {
namespace {
namespace tuned_toml_test {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// Example 2 at a 4 ms step as a user writes it: comments, a dotted key, a multi-line array,
// an inline table (the noise, whose seed smc tune adds), three variables whose starts (the
// middles of their ranges) are not the file's values, a short search.
const char* kStart = R"(# my tuning of example 2
title = "tune test"   # shown in reports
smoothing.delta = 0.5  # boundary layer

[plant]
plugin = "aircraft_longitudinal"
[surface]
Q = "identity"
[reaching]
lambda = [
  -3.0,   # dE_cmd
  -3.0,   # dTH_cmd
]
rho = 10.0   # the paper's
nonlinear_on = "state"
[reference]
output = "h"
kind = "ramp_hold"
rate = 50.0
hold_after = 4.0
[simulation]
t_final = 15.0
dt = 0.004
noise = { std = { q = 0.0005, alpha = 0.0005 }, bandwidth_hz = 25.0 }

[requirements]
bounds = ["max_abs_error.h <= 50"]

[tune]
global_evaluations = 6
local_evaluations = 4
validation_realizations = 0
[[tune.variables]]
key = "reaching.rho"
min = 0
max = 16
[[tune.variables]]
key = "reaching.lambda[1]"
min = -4
max = -1
[[tune.variables]]
key = "smoothing.delta"
min = 0.05
max = 2
log = true
)";

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

struct Tuned {
  compose::TuneJob job;
  study::TuneResult result;
  std::string text;
};

Tuned tune(const compose::Config& config) {
  Tuned t{compose::prepare_tune(config, test::real_plugins()), {}, {}};
  t.result = compose::run_tune(t.job);
  t.text = report::tuned_toml(t.job, t.result);
  return t;
}

compose::Config start() {
  compose::Config c = compose::Config::from_string(kStart, "start.toml", SMC_PROJECT_DIR);
  c.apply_override("reference.rate=40");
  c.apply_override("simulation.integrator=rk4");
  c.remove_key("title");
  return c;
}

// Reads tuned.toml back with the project's reader: every value is the tuner's choice (toml++'s
// own comparison of the whole document), and the tuned keys read as the tuned numbers.
void expect_reads_back(const Tuned& t) {
  const compose::Config again = compose::Config::from_string(t.text, "tuned.toml", SMC_PROJECT_DIR);
  EXPECT_TRUE(again.root() == t.job.scenarios->tuned(t.result.best.values).root()) << t.text;
  const compose::Section top = again.top();
  EXPECT_EQ(top.table("reaching").number("rho"), t.result.best.values[0]);
  EXPECT_EQ(top.table("reaching").vector("lambda")(1), t.result.best.values[1]);
  EXPECT_EQ(top.table("smoothing").number("delta"), t.result.best.values[2]);
}

TEST(TunedToml, IsTheUsersTextWithOnlyWhatSmcTuneChangedEditedIn) {
  const Tuned t = tune(start());
  expect_reads_back(t);
  // A header of comments, a blank line, then the user's lines: each the same, or one of those
  // smc tune changed (its key kept, a note appended), or the one --set added.
  const std::vector<std::string> before = lines(kStart), after = lines(t.text);
  std::size_t j = 0;
  while (j < after.size() && !after[j].empty()) EXPECT_THAT(after[j++], StartsWith("#"));
  ASSERT_LT(j, after.size());
  ++j;
  // Each line smc tune changes: the user's line, how the new one starts (the key, indentation
  // and all) and how it ends (the user's comment, then the note).
  struct Change {
    std::string old, starts, ends;
  };
  const std::vector<Change> changes{
      {"title = \"tune test\"   # shown in reports",
       "# title = \"tune test\"   # shown in reports  # from --unset title", ""},
      {"smoothing.delta = 0.5  # boundary layer", "smoothing.delta = ",
       "  # boundary layer  # smoothing.delta tuned in [0.05, 2] (log scale), was 0.5"},
      {"  -3.0,   # dTH_cmd", "  -",
       ",   # dTH_cmd  # reaching.lambda[1] tuned in [-4, -1], was -3.0"},
      {"rho = 10.0   # the paper's",
       "rho = ", "   # the paper's  # reaching.rho tuned in [0, 16], was 10.0"},
      {"rate = 50.0", "rate = 40  # from --set reference.rate=40, was 50.0", ""},
      {"noise = { std = { q = 0.0005, alpha = 0.0005 }, bandwidth_hz = 25.0 }",
       "noise = { std = { q = 0.0005, alpha = 0.0005 }, bandwidth_hz = 25.0, seed = ",
       " }  # the noise of scenario 'nominal' (each scenario's seed is derived from tune.seed); "
       "not in the file before"}};
  std::size_t changed = 0;
  for (const std::string& line : before) {
    ASSERT_LT(j, after.size()) << t.text;
    if (after[j] == line) {
      ++j;
      continue;
    }
    bool known = false;
    for (const Change& c : changes) {
      if (c.old != line) continue;
      known = true;
      ++changed;
      EXPECT_THAT(after[j], StartsWith(c.starts));
      EXPECT_THAT(after[j], testing::EndsWith(c.ends));
    }
    EXPECT_TRUE(known) << "changed: '" << line << "' to '" << after[j] << "'";
    ++j;
    // The key --set added goes after the last key of [simulation].
    if (line.rfind("noise = ", 0) == 0) {
      ASSERT_LT(j, after.size());
      EXPECT_EQ(after[j++],
                "integrator = \"rk4\"  # from --set simulation.integrator=rk4; not in the file "
                "before");
    }
  }
  EXPECT_EQ(changed, changes.size()) << t.text;
  EXPECT_EQ(j, after.size()) << t.text;
}

TEST(TunedToml, WithoutAFileItIsTheWholeConfigurationAndSaysSo) {
  const compose::Config given = start();
  const Tuned t = tune(compose::Config::from_table(given.root(), "<dict>", SMC_PROJECT_DIR));
  EXPECT_THAT(t.text, HasSubstr("# No file was given (<dict>): below, the whole configuration"));
  expect_reads_back(t);
}

TEST(TunedToml, WhatCannotBeEditedInPlaceFallsBackToTheWholeConfigurationAndSaysWhy) {
  compose::Config c = start();
  c.remove_key("simulation.noise.bandwidth_hz");  // A key inside an inline table.
  const Tuned t = tune(c);
  EXPECT_THAT(t.text, HasSubstr("# start.toml could not be edited in place "
                                "(simulation.noise.bandwidth_hz is removed, but the file writes "
                                "it inside another value)"));
  expect_reads_back(t);
}

// A plugin given by a path relative to the file's folder: tuned.toml is written elsewhere, so
// it carries the absolute path, and flies the same plant from any folder.
TEST(TunedToml, ARelativePluginPathIsMadeAbsolute) {
  const std::filesystem::path so =
      std::filesystem::path(SMC_REAL_PLUGIN_DIR) / "aircraft_longitudinal.so";
  const std::string relative = std::filesystem::relative(so, SMC_PROJECT_DIR).string();
  ASSERT_TRUE(std::filesystem::path(relative).is_relative()) << relative;
  std::string text = kStart;
  const std::string by_name = "plugin = \"aircraft_longitudinal\"";
  text.replace(text.find(by_name), by_name.size(), "plugin = \"" + relative + "\"");
  const Tuned t = tune(compose::Config::from_string(text, "start.toml", SMC_PROJECT_DIR));
  const std::string absolute = std::filesystem::weakly_canonical(so).string();
  EXPECT_THAT(t.text, HasSubstr("plugin = \"" + absolute + "\"  # made absolute"));
  // Read from another folder, it loads the same plant.
  const compose::Config elsewhere =
      compose::Config::from_string(t.text, "tuned.toml", std::filesystem::temp_directory_path());
  const compose::SimulationJob job = compose::prepare_simulation(elsewhere, test::real_plugins());
  EXPECT_EQ(std::filesystem::weakly_canonical(job.plant.path), absolute);
}

}  // namespace tuned_toml_test
}  // namespace
}  // namespace smc
