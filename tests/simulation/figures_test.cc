// The figures a paper would print: every panel labelled with its unit, names literal, limits
// and s = 0 drawn and titled, angles in degrees on request, and every script rendered by
// gnuplot itself without a warning.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/output/gnuplot.h>
#include <smc/output/plot_data.h>
#include <smc/output/plots.h>
#include <smc/report/run_files.h>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

#include <simulation/sim_test_util.h>
#include <support/expect.h>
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

output::PlotLayout layout() {
  return output::plot_layout(example2().result.trajectory, example2().job.plant.info, 1,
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
  const auto scripts = output::figure_scripts({{"plot.bin", "", 20}}, layout(), "png");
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
  EXPECT_EQ(states[0], output::gnuplot_string("u [ft/s]"));
  EXPECT_EQ(states[4], output::gnuplot_string("h [ft]"));
  EXPECT_EQ(states[6], output::gnuplot_string("dTH"));  // Dimensionless "-": no unit shown.
  const std::string actual = by_file["actual_inputs.png"];
  EXPECT_EQ(ylabels(actual)[0], output::gnuplot_string("actual_dE_cmd [rad]"));
  EXPECT_THAT(actual, HasSubstr(output::gnuplot_string("lower limit -0.4363")));
  EXPECT_THAT(actual, HasSubstr(output::gnuplot_string("upper limit 0.2618")));
  EXPECT_THAT(by_file["sliding.png"], HasSubstr(output::gnuplot_string("s = 0")));
  const std::string tracking = by_file["tracking.png"];
  EXPECT_EQ(ylabels(tracking)[1], output::gnuplot_string("error h [ft]"));
  EXPECT_THAT(tracking, Not(HasSubstr("tracking: tracking")));
}

TEST(Figures, ALongTitleIsWrappedAtSpacesWithWhatTheFigureShowsOnItsOwnLine) {
  output::PlotLayout l = layout();
  l.title =
      "Paper example 2 tuned over nominal, 25% loss of B_LO and a 50% slower elevator, "
      "tuned, scenario dB25 with a few more words to need a third line of text here";
  for (const auto& [file, script] : output::figure_scripts({{"plot.bin", "", 20}}, l, "png")) {
    const std::string set = "set multiplot layout ";
    const std::size_t at = script.find(set);
    ASSERT_NE(at, std::string::npos);
    const std::string line = script.substr(at, script.find('\n', at) - at);
    const std::string title = line.substr(line.find(" title ") + 7);
    const std::size_t cols = file == "states.png" ? 2 : 1;
    std::size_t from = 1, lines = 0;
    for (std::size_t nl = title.find("\\n");; nl = title.find("\\n", from)) {
      const std::size_t end = nl == std::string::npos ? title.size() - 1 : nl;
      EXPECT_LE(end - from, 95 * cols) << file << ": " << title;
      ++lines;
      if (nl == std::string::npos) break;
      from = nl + 2;
    }
    if (cols == 1) {  // Two 640 px columns fit it on one line.
      EXPECT_GE(lines, 3u) << file << ": " << title;
    }
    if (file == "commanded_inputs.png") {  // What it shows, whole, on the last line.
      EXPECT_TRUE(title.ends_with("\\ncommanded inputs\"")) << title;
    }
  }
}

// Every "plot" line of a script.
std::vector<std::string> plots(const std::string& script) {
  std::vector<std::string> out;
  std::istringstream lines(script);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("plot ", 0) == 0) out.push_back(line);
  }
  return out;
}

TEST(Figures, TheCommandedInputsAreDrawnAgainstTheLimitsTheyAreClippedTo) {
  const auto scripts = output::figure_scripts({{"plot.bin", "", 20}}, layout(), "png");
  std::map<std::string, std::string> by_file(scripts.begin(), scripts.end());
  // The elevator's limits, -25 and +15 degrees (the plant's input_min, input_max), on its panel
  // alone: the throttle has none.
  const std::vector<std::string> lines = plots(by_file["commanded_inputs.png"]);
  ASSERT_EQ(lines.size(), 2u);
  for (const char* limit : {"lower limit -0.4363", "upper limit 0.2618"}) {
    EXPECT_THAT(lines[0], HasSubstr(output::gnuplot_string(limit)));
    EXPECT_THAT(lines[1], Not(HasSubstr(output::gnuplot_string(limit))));
  }
  // The line is drawn at the limit itself: -25° in rad to 4 digits.
  const std::regex at("(-?[0-9.]+) with lines dt 2");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(lines[0], m, at)) << lines[0];
  EXPECT_NEAR(std::stod(m[1]), -25.0 * std::numbers::pi / 180.0, 1e-12);
  // The same in degrees, even when actual_inputs is not drawn (smc plot --figures).
  output::PlotLayout l = layout();
  l.actual.clear();
  output::show_degrees(l);
  const auto deg = output::figure_scripts({{"plot.bin", "", 20}}, l, "png");
  EXPECT_THAT(deg.front().second, HasSubstr(output::gnuplot_string("lower limit -25")));
  EXPECT_THAT(deg.front().second, HasSubstr(output::gnuplot_string("upper limit 15")));
}

TEST(Figures, TrackingZoomsOnTheFinalWindowOnAScaleThatHoldsZero) {
  output::PlotLayout l = layout();
  l.final_window_start = 1.6;
  const auto scripts = output::figure_scripts({{"plot.bin", "", 20}}, l, "png");
  std::map<std::string, std::string> by_file(scripts.begin(), scripts.end());
  const std::string tracking = by_file["tracking.png"];
  const std::vector<std::string> labels = ylabels(tracking);
  ASSERT_EQ(labels.size(), 3u);  // Output and command, the error, the error's final window.
  EXPECT_EQ(labels[2], output::gnuplot_string("error h [ft]"));
  // The zoom starts where the final window does and its y range is the window's, 0 included
  // (the error of the run is scaled by the initial step); the next panel is autoscaled again.
  const std::size_t zoom = tracking.find("set xrange [1.6:*]\nset yrange [*<0:0<*]\nplot ");
  ASSERT_NE(zoom, std::string::npos) << tracking;
  EXPECT_NE(tracking.find("set xrange [*:*]\nset yrange [*:*]", zoom), std::string::npos);
  EXPECT_THAT(tracking, HasSubstr(output::gnuplot_string("h - command, final window t >= 1.6 s")));
  // Both error panels plot the error column: plot_rows() appends it after the trajectory's.
  const std::string error =
      "using 1:($" + std::to_string(example2().result.trajectory.columns.size() + 1) + ")";
  const std::vector<std::string> lines = plots(tracking);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_THAT(lines[1], HasSubstr(error));
  EXPECT_THAT(lines[2], HasSubstr(error));
  // Unknown final window (NaN): two panels, as a run without metrics has.
  EXPECT_EQ(
      ylabels(output::figure_scripts({{"plot.bin", "", 20}}, layout(), "png").back().second).size(),
      2u);
}

TEST(Figures, ATenMegabyteTitleGivesScriptsOfBoundedSizeWithItsStartShown) {
  output::PlotLayout l = layout();
  std::string title = "Example 2 ";
  while (title.size() < 10'000'000) title += "with a very long title ";
  l.title = title;
  const auto scripts = output::figure_scripts({{"plot.bin", "", 20}}, l, "png");
  ASSERT_EQ(scripts.size(), 5u);
  for (const auto& [file, script] : scripts) {
    EXPECT_LT(script.size(), 20'000u) << file;
    const std::size_t at = script.find("title \"Example 2 with a very");
    ASSERT_NE(at, std::string::npos) << file;
    const std::string line = script.substr(at, script.find('\n', at) - at);
    EXPECT_THAT(line, HasSubstr("...\\n")) << file;  // Cut, then what the figure shows.
  }
}

TEST(Figures, AnglesInDegreesOnRequest) {
  output::PlotLayout l = layout();
  output::show_degrees(l);
  const auto scripts = output::figure_scripts({{"plot.bin", "", 20}}, l, "svg");
  std::map<std::string, std::string> by_file(scripts.begin(), scripts.end());
  const std::vector<std::string> states = ylabels(by_file["states.svg"]);
  EXPECT_EQ(states[1], output::gnuplot_string("alpha [deg]"));
  EXPECT_EQ(states[2], output::gnuplot_string("q [deg/s]"));
  EXPECT_EQ(states[0], output::gnuplot_string("u [ft/s]"));         // Not an angle.
  EXPECT_THAT(by_file["states.svg"], HasSubstr("57.29577951308"));  // 180/π.
  EXPECT_THAT(by_file["actual_inputs.svg"], HasSubstr(output::gnuplot_string("lower limit -25")));
  EXPECT_THAT(by_file["states.svg"], HasSubstr("set terminal svg"));
}

TEST(Figures, GnuplotRendersEveryScriptWithoutAWarning) {
  const fs::path gnuplot = output::find_gnuplot();
  if (gnuplot.empty()) GTEST_SKIP() << "gnuplot is not installed (scripts/setup.sh installs it)";
  test::TempDir dir;
  const Trajectory& t = example2().result.trajectory;
  const output::PlotData rows = output::plot_rows({t.columns, t.data}, layout().tracking);
  output::write_plot_file(dir.path() / "plot.bin", rows);
  output::PlotLayout l = layout();
  for (const bool degrees : {false, true}) {
    if (degrees) output::show_degrees(l);
    std::vector<output::GnuplotJob> jobs;
    const auto scripts = output::figure_scripts({{"plot.bin", "", rows.columns.size()}}, l, "png");
    for (const auto& [file, script] : scripts) {
      std::ofstream(dir.path() / (file + ".gp")) << script;
      jobs.push_back({file + ".gp", file});
    }
    const auto outcomes = output::run_gnuplot(gnuplot, dir.path(), jobs, std::chrono::seconds(60));
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      EXPECT_TRUE(outcomes[i].ok) << jobs[i].output << ": " << outcomes[i].message;
      EXPECT_EQ(outcomes[i].message, "") << jobs[i].output << " warned";
    }
  }
}

TEST(PlotData, TheReducedTrajectoryKeepsTheEnvelopeOfAChatteringSignal) {
  // 10000 rows: t, u switching +-1 every row (a discontinuous law), r = 0.5 t, x = t.
  output::PlotData d;
  d.columns = {"t", "u", "r", "x"};
  d.data.resize(10000, 4);
  for (Eigen::Index k = 0; k < d.data.rows(); ++k) {
    const double t = 1e-3 * static_cast<double>(k);
    d.data.row(k) << t, (k % 2 == 0 ? 1.0 : -1.0), 0.5 * t, t;
  }
  const output::PlotData rows = output::plot_rows(d, {{3, 2}});  // error = x - r = 0.5 t.
  EXPECT_EQ(rows.columns, (std::vector<std::string>{"t", "u", "r", "x", "e0"}));
  ASSERT_EQ(rows.data.rows(), 2 * output::kPlotBuckets + 1);  // Two per bucket, the last.
  for (Eigen::Index k = 0; k < rows.data.rows(); ++k) {
    EXPECT_LE(std::abs(rows.data(k, 1)), 1.0);
    EXPECT_NEAR(rows.data(k, 4), 0.5 * rows.data(k, 3), 1e-2);  // Within a bucket.
  }
  EXPECT_EQ(rows.data.col(1).minCoeff(), -1.0);  // The chatter's whole amplitude survives.
  EXPECT_EQ(rows.data.col(1).maxCoeff(), 1.0);
  EXPECT_EQ(rows.data(rows.data.rows() - 1, 0), d.data(d.data.rows() - 1, 0));  // Last instant.
  // Short trajectories pass through whole, error column added.
  output::PlotData small = d;
  small.data.conservativeResize(10, Eigen::NoChange);
  const output::PlotData whole = output::plot_rows(small, {{3, 2}});
  EXPECT_EQ(whole.data.leftCols(4), small.data);
  EXPECT_EQ(whole.data.col(4), small.data.col(3) - small.data.col(2));
}

TEST(PlotData, AMonotoneStretchIsDrawnAlongItsSamplesNotAsAStaircase) {
  // 10000 rows of a transient: x = t² rising, y = -3 t falling, both exact at every instant.
  output::PlotData d;
  d.columns = {"t", "x", "y"};
  d.data.resize(10000, 3);
  for (Eigen::Index k = 0; k < d.data.rows(); ++k) {
    const double t = 1e-3 * static_cast<double>(k);
    d.data.row(k) << t, t * t, -3.0 * t;
  }
  const output::PlotData rows = output::plot_rows(d, {});
  ASSERT_EQ(rows.data.rows(), 2 * output::kPlotBuckets + 1);
  // Each reduced row is a point of the curve: the value at its own instant (a min/max pair at
  // one instant would be a vertical step).
  for (Eigen::Index k = 0; k < rows.data.rows(); ++k) {
    const double t = rows.data(k, 0);
    EXPECT_DOUBLE_EQ(rows.data(k, 1), t * t) << "row " << k;
    EXPECT_DOUBLE_EQ(rows.data(k, 2), -3.0 * t) << "row " << k;
  }
  for (Eigen::Index k = 1; k < rows.data.rows(); ++k) {
    EXPECT_GE(rows.data(k, 0), rows.data(k - 1, 0));  // Time never runs back.
  }
}

TEST(PlotData, ThePlotFileIsTheRowsAsDoubles) {
  test::TempDir dir;
  output::PlotData d;
  d.columns = {"t", "x"};
  d.data.resize(2, 2);
  d.data << 0.0, 1.5, 0.1, -2.25;
  output::write_plot_file(dir.path() / "p.bin", d);
  std::ifstream in(dir.path() / "p.bin", std::ios::binary);
  std::vector<double> back(4);
  in.read(reinterpret_cast<char*>(back.data()), 4 * sizeof(double));
  EXPECT_EQ(back, (std::vector<double>{0.0, 1.5, 0.1, -2.25}));
  EXPECT_EQ(output::plot_file_format(2), "binary format=\"%2double\"");
}

TEST(PlotData, ATrajectoryThatIsNotNumbersIsRefusedWithItsLine) {
  test::TempDir dir;
  std::ofstream(dir.path() / "t.csv") << "t,x\n0,1\n0.1,oops\n";
  EXPECT_THAT(test::message_of([&] { output::read_trajectory_csv(dir.path() / "t.csv"); }),
              HasSubstr("line 3: column 2 is not a number"));
  std::ofstream(dir.path() / "ok.csv") << "t,x\n0,1\n0.1,2\n";
  const output::PlotData ok = output::read_trajectory_csv(dir.path() / "ok.csv");
  ASSERT_EQ(ok.data.rows(), 2);
  EXPECT_EQ(ok.data(1, 1), 2.0);
}

}  // namespace figures_test
}  // namespace
}  // namespace smc
