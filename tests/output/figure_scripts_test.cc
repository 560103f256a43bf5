// figure_scripts.cc: the gnuplot scripts of a run's figures (figure_scripts(), plots.h) for a
// layout written here: one script per figure, each naming its output and every data file it
// reads (and no other), units on the axes, the limits dashed, the zoomed error panel only with
// a final window, and scripts whose size does not grow with the title's.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/output/gnuplot.h>
#include <smc/output/plot_data.h>
#include <smc/output/plots.h>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "support/expect.h"

namespace smc {
namespace {
namespace output_figure_scripts_test {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
    ++n;
  }
  return n;
}

// Columns: 0 t, 1 x, 2 v, 3 u (commanded), 4 u (actual), 5 s1, 6 x_ref, 7 error of x.
output::PlotLayout layout(const std::string& title = "A study") {
  output::PlotLayout l;
  l.title = title;
  l.states = {{"x", "m", 1, 1.0}, {"v", "m/s", 2, 1.0}};
  l.inputs = {{"u", "A", 3, 1.0}};
  l.actual = {{"u", "A", 4, 1.0}};
  l.limits = {{0.0, 3.0}};
  l.sliding = {{"s1", "", 5, 1.0}};
  l.tracking = {{1, 6}};
  l.tracking_outputs = {{"x", "m", 1, 1.0}};
  l.error_columns = {7};
  return l;
}

const std::vector<output::PlotSource> kTwo = {{"run_a/plot.dat", "a", 8},
                                              {"run_b/plot.dat", "b", 8}};

std::map<std::string, std::string> scripts(const std::vector<output::PlotSource>& sources,
                                           const output::PlotLayout& l,
                                           const std::string& format = "png") {
  std::map<std::string, std::string> out;
  for (const auto& [name, script] : output::figure_scripts(sources, l, format)) {
    EXPECT_FALSE(out.contains(name)) << name << " twice";
    out[name] = script;
  }
  return out;
}

TEST(OutputFigureScripts, OneScriptPerFigureEachWritingItsOwnFile) {
  for (const std::string format : {"png", "svg", "pdf"}) {
    const auto s = scripts(kTwo, layout(), format);
    const std::set<std::string> expected = {"commanded_inputs." + format, "actual_inputs." + format,
                                            "states." + format, "sliding." + format,
                                            "tracking." + format};
    std::set<std::string> names;
    for (const auto& [name, script] : s) names.insert(name);
    EXPECT_EQ(names, expected);
    for (const auto& [name, script] : s) {
      EXPECT_TRUE(contains(script, "set output " + output::gnuplot_string(name))) << script;
      EXPECT_EQ(count(script, "set output "), 1u) << name;
    }
  }
  EXPECT_TRUE(contains(scripts(kTwo, layout(), "svg")["states.svg"], "set terminal svg"));
  EXPECT_TRUE(contains(scripts(kTwo, layout(), "pdf")["states.pdf"], "pdfcairo"));
  EXPECT_TRUE(contains(scripts(kTwo, layout(), "png")["states.png"], "pngcairo"));
}

TEST(OutputFigureScripts, ABadFormatIsRefused) {
  EXPECT_THROW((void)output::figure_scripts(kTwo, layout(), "jpeg"), Error);
  EXPECT_THROW(output::check_plot_format("PNG "), Error);
  EXPECT_NO_THROW(output::check_plot_format("svg"));
}

TEST(OutputFigureScripts, EveryCurveReadsANamedSourceAndEverySourceIsRead) {
  const auto s = scripts(kTwo, layout());
  for (const auto& [name, script] : s) {
    // Each curve is "<file> <format> using 1:...": count the curves, and those of our files.
    std::size_t ours = 0;
    for (const output::PlotSource& src : kTwo) {
      const std::string read = output::gnuplot_string(src.file) + " " +
                               output::plot_file_format(src.columns) + " using 1:";
      EXPECT_GE(count(script, read), 1u) << src.file << " not read by " << name << ":\n" << script;
      ours += count(script, read);
    }
    EXPECT_EQ(ours, count(script, " using 1:")) << name << " reads a file not given:\n" << script;
  }
}

TEST(OutputFigureScripts, EachPanelShowsItsSignalWithItsUnit) {
  const auto s = scripts(kTwo, layout());
  const std::string& states = s.at("states.png");
  EXPECT_TRUE(contains(states, "set ylabel " + output::gnuplot_string("x [m]"))) << states;
  EXPECT_TRUE(contains(states, "set ylabel " + output::gnuplot_string("v [m/s]"))) << states;
  EXPECT_TRUE(contains(states, "using 1:($2)")) << states;  // Column 1 is gnuplot's $2.
  EXPECT_TRUE(contains(states, "using 1:($3)")) << states;
  EXPECT_TRUE(contains(s.at("commanded_inputs.png"), "using 1:($4)"));
  EXPECT_TRUE(contains(s.at("actual_inputs.png"), "using 1:($5)"));
  EXPECT_TRUE(contains(s.at("sliding.png"), "using 1:($6)"));
  // A signal without a unit is labelled by its name alone.
  EXPECT_TRUE(contains(s.at("sliding.png"), "set ylabel " + output::gnuplot_string("s1")));
  // Each curve named by its run.
  EXPECT_TRUE(contains(states, output::gnuplot_string("a: x"))) << states;
  EXPECT_TRUE(contains(states, output::gnuplot_string("b: x"))) << states;
}

TEST(OutputFigureScripts, FiniteLimitsAreDashedOnBothInputFigures) {
  const auto s = scripts(kTwo, layout());
  for (const char* figure : {"commanded_inputs.png", "actual_inputs.png"}) {
    const std::string& script = s.at(figure);
    EXPECT_TRUE(contains(script, ", 0 with lines dt 2")) << script;
    EXPECT_TRUE(contains(script, ", 3 with lines dt 2")) << script;
    EXPECT_TRUE(contains(script, output::gnuplot_string("upper limit 3"))) << script;
  }
  // An input without limits has no dashed limit line.
  output::PlotLayout free = layout();
  const double inf = std::numeric_limits<double>::infinity();
  free.limits = {{-inf, inf}};
  for (const auto& [name, script] : scripts(kTwo, free)) {
    EXPECT_FALSE(contains(script, "limit")) << name << ":\n" << script;
  }
  // Only the finite one of a half-open range.
  free.limits = {{-inf, 2.5}};
  const std::string one = scripts(kTwo, free).at("commanded_inputs.png");
  EXPECT_TRUE(contains(one, ", 2.5 with lines dt 2")) << one;
  EXPECT_FALSE(contains(one, "lower limit")) << one;
}

TEST(OutputFigureScripts, TrackingShowsTheOutputItsCommandAndTheError) {
  output::PlotLayout l = layout();
  const std::string plain = scripts(kTwo, l).at("tracking.png");
  EXPECT_TRUE(contains(plain, "using 1:($2)")) << plain;  // The output x.
  EXPECT_TRUE(contains(plain, "$7")) << plain;            // Its command.
  EXPECT_TRUE(contains(plain, "$8")) << plain;            // The error column.
  // With a final window, one more panel of the error from there.
  l.final_window_start = 12.5;
  const std::string zoomed = scripts(kTwo, l).at("tracking.png");
  EXPECT_TRUE(contains(zoomed, "12.5")) << zoomed;
  EXPECT_FALSE(contains(plain, "12.5")) << plain;
  EXPECT_GT(count(zoomed, "plot "), count(plain, "plot "));
  // Without tracking, no tracking figure.
  l.tracking.clear();
  l.tracking_outputs.clear();
  l.error_columns.clear();
  EXPECT_FALSE(scripts(kTwo, l).contains("tracking.png"));
}

TEST(OutputFigureScripts, TheTitleIsShownAndTheScriptsDoNotGrowWithIt) {
  const auto titled = scripts(kTwo, layout("Maglev hold at 8 mm"));
  for (const auto& [name, script] : titled) {
    EXPECT_TRUE(contains(script, "Maglev hold at 8 mm")) << name;
  }
  const std::string long_title(5000, 'x');
  const std::string longer_title(50000, 'x');
  const auto a = scripts(kTwo, layout(long_title));
  const auto b = scripts(kTwo, layout(longer_title));
  for (const auto& [name, script] : a) {
    EXPECT_EQ(script.size(), b.at(name).size()) << name;
    EXPECT_LT(script.size(), 20000u) << name;
  }
}

TEST(OutputFigureScripts, ASignalsLayoutIsOneFigureOfItsSeries) {
  output::PlotLayout l = layout();
  l.signals = {{"v", "m/s", 2, 1.0}, {"u", "A", 3, 1.0}};
  const auto s = scripts(kTwo, l);
  ASSERT_EQ(s.size(), 1u);
  ASSERT_TRUE(s.contains("signals.png"));
  const std::string& script = s.at("signals.png");
  EXPECT_TRUE(contains(script, "using 1:($3)")) << script;
  EXPECT_TRUE(contains(script, "using 1:($4)")) << script;
  EXPECT_FALSE(contains(script, "using 1:($6)")) << script;  // Not the sliding variable.
}

TEST(OutputFigureScripts, DegreesScaleTheCurve) {
  output::PlotLayout l = layout();
  l.states = {{"theta", "rad", 1, 1.0}};
  output::show_degrees(l);
  ASSERT_EQ(l.states.size(), 1u);
  EXPECT_EQ(l.states[0].unit, "deg");
  EXPECT_NEAR(l.states[0].scale, 180.0 / M_PI, 1e-12);
  const std::string script = scripts(kTwo, l).at("states.png");
  EXPECT_TRUE(contains(script, "*$2)")) << script;
  EXPECT_TRUE(contains(script, "57.29")) << script;
}

}  // namespace output_figure_scripts_test
}  // namespace
}  // namespace smc
