// The figures a paper would print: every panel labelled with its unit, names literal, limits
// and s = 0 drawn and titled, angles in degrees on request, and every script rendered by
// gnuplot itself without a warning.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/compose/gnuplot.h>
#include <smc/compose/plots.h>
#include <smc/compose/run_files.h>
#include <filesystem>
#include <fstream>
#include <regex>

#include <simulation/sim_test_util.h>
#include <support/run_command.h>

namespace smc {
namespace {
namespace figures_test {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// Example 2 flown for 2 s: a trajectory and the job it came from.
struct Flown {
  compose::SimulationJob job;
  SimulationResult result;
};

const Flown& example2() {
  static const Flown f = [] {
    Flown out{
        test::example_job("aircraft_longitudinal/examples/example2.toml", {"simulation.t_final=2"}),
        {}};
    out.result = compose::run_simulation(out.job);
    return out;
  }();
  return f;
}

compose::PlotLayout layout() {
  return compose::plot_layout(example2().result.trajectory, example2().job.plant.info, 1,
                              "Example 2");
}

// Every "set ylabel" of a script.
std::vector<std::string> ylabels(const std::string& script) {
  std::vector<std::string> out;
  const std::regex re("set ylabel (\"[^\"]*\")");
  for (auto it = std::sregex_iterator(script.begin(), script.end(), re);
       it != std::sregex_iterator(); ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}

TEST(Figures, EveryPanelIsLabelledWithItsUnitAndNamesAreLiteral) {
  const auto scripts = compose::figure_scripts({{"trajectory.csv", ""}}, layout(), "png");
  ASSERT_EQ(scripts.size(), 5u);
  std::map<std::string, std::string> by_file(scripts.begin(), scripts.end());
  for (const auto& [file, script] : scripts) {
    EXPECT_THAT(script, HasSubstr("noenhanced")) << file;       // dE_cmd, not dE with a subscript.
    EXPECT_THAT(script, HasSubstr("set key tmargin")) << file;  // Legends off the data.
    EXPECT_THAT(script, HasSubstr("set xlabel 't [s]'")) << file;
    EXPECT_FALSE(ylabels(script).empty()) << file;
  }
  const std::vector<std::string> states = ylabels(by_file["states.png"]);
  ASSERT_EQ(states.size(), 8u);
  EXPECT_EQ(states[0], compose::gnuplot_string("u [ft/s]"));
  EXPECT_EQ(states[4], compose::gnuplot_string("h [ft]"));
  EXPECT_EQ(states[6], compose::gnuplot_string("dTH"));  // Dimensionless "-": no unit shown.
  const std::string actual = by_file["actual_inputs.png"];
  EXPECT_EQ(ylabels(actual)[0], compose::gnuplot_string("actual_dE_cmd [rad]"));
  EXPECT_THAT(actual, HasSubstr(compose::gnuplot_string("lower limit -0.4363")));
  EXPECT_THAT(actual, HasSubstr(compose::gnuplot_string("upper limit 0.2618")));
  EXPECT_THAT(by_file["sliding.png"], HasSubstr(compose::gnuplot_string("s = 0")));
  const std::string tracking = by_file["tracking.png"];
  EXPECT_EQ(ylabels(tracking)[1], compose::gnuplot_string("error h [ft]"));
  EXPECT_THAT(tracking, Not(HasSubstr("tracking: tracking")));
}

TEST(Figures, AnglesInDegreesOnRequest) {
  compose::PlotLayout l = layout();
  compose::show_degrees(l);
  const auto scripts = compose::figure_scripts({{"trajectory.csv", ""}}, l, "svg");
  std::map<std::string, std::string> by_file(scripts.begin(), scripts.end());
  const std::vector<std::string> states = ylabels(by_file["states.svg"]);
  EXPECT_EQ(states[1], compose::gnuplot_string("alpha [deg]"));
  EXPECT_EQ(states[2], compose::gnuplot_string("q [deg/s]"));
  EXPECT_EQ(states[0], compose::gnuplot_string("u [ft/s]"));        // Not an angle.
  EXPECT_THAT(by_file["states.svg"], HasSubstr("57.29577951308"));  // 180/π.
  EXPECT_THAT(by_file["actual_inputs.svg"], HasSubstr(compose::gnuplot_string("lower limit -25")));
  EXPECT_THAT(by_file["states.svg"], HasSubstr("set terminal svg"));
}

TEST(Figures, GnuplotRendersEveryScriptWithoutAWarning) {
  const fs::path gnuplot = compose::find_gnuplot();
  if (gnuplot.empty()) GTEST_SKIP() << "gnuplot is not installed (scripts/setup.sh installs it)";
  test::TempDir dir;
  {
    std::ofstream(dir.path() / "trajectory.csv")
        << compose::trajectory_csv(example2().result.trajectory);
  }
  compose::PlotLayout l = layout();
  for (const bool degrees : {false, true}) {
    if (degrees) compose::show_degrees(l);
    std::vector<compose::GnuplotJob> jobs;
    const auto scripts = compose::figure_scripts({{"trajectory.csv", ""}}, l, "png");
    for (const auto& [file, script] : scripts) {
      std::ofstream(dir.path() / (file + ".gp")) << script;
      jobs.push_back({file + ".gp", file});
    }
    const auto outcomes = compose::run_gnuplot(gnuplot, dir.path(), jobs, std::chrono::seconds(60));
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      EXPECT_TRUE(outcomes[i].ok) << jobs[i].output << ": " << outcomes[i].message;
      EXPECT_EQ(outcomes[i].message, "") << jobs[i].output << " warned";
    }
  }
}

}  // namespace figures_test
}  // namespace
}  // namespace smc
