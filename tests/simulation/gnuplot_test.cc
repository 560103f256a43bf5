// gnuplot_string() against gnuplot itself: whatever the text, gnuplot reads the literal back as
// exactly that text, and nothing in it runs.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <smc/output/gnuplot.h>
#include <smc/output/palette.h>
#include "support/run_command.h"

namespace smc {
namespace {
namespace gnuplot_test {

namespace fs = std::filesystem;
using output::gnuplot_string;

const std::vector<std::string>& hostile() {
  static const std::vector<std::string> texts = {
      "plain text 1.5 [ft/s]",
      "x\"; system \"touch pwned_a\"; print \"",
      "x'; system('touch pwned_b'); print '",
      "`touch pwned_c`",
      "@mac system \"touch pwned_d\"",
      "$HOME ${x} $(touch pwned_e) \\\\ \\ \\\"",
      "tab\there, newline\nsystem \"touch pwned_f\"",
      "{/Symbol a}_x^2 & ~ # comment",
      "unicode: alpha \xCE\xB1, degrees \xC2\xB0",
  };
  return texts;
}

// What gnuplot_string promises to show: control characters as spaces.
std::string shown(const std::string& text) {
  std::string out = text;
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) c = ' ';
  }
  return out;
}

TEST(GnuplotString, OnlySafeCharactersAppearInTheLiteral) {
  std::mt19937 random(7);
  std::vector<std::string> texts = hostile();
  for (int i = 0; i < 200; ++i) {  // Random bytes too.
    std::string t(1 + random() % 60, '\0');
    for (char& c : t) c = static_cast<char>(random() % 256);
    texts.push_back(t);
  }
  for (const std::string& t : texts) {
    const std::string lit = gnuplot_string(t);
    ASSERT_GE(lit.size(), 2u);
    EXPECT_EQ(lit.front(), '"');
    EXPECT_EQ(lit.back(), '"');
    const std::string inner = lit.substr(1, lit.size() - 2);
    for (std::size_t i = 0; i < inner.size(); ++i) {
      const char c = inner[i];
      if (c == '\\') {  // Always a three-digit octal escape.
        ASSERT_LE(i + 3, inner.size() - 1) << lit;
        for (int d = 1; d <= 3; ++d) EXPECT_TRUE(inner[i + d] >= '0' && inner[i + d] <= '7') << lit;
        i += 3;
        continue;
      }
      EXPECT_EQ(std::string("\"'`@$#\n\r{}^&~!").find(c), std::string::npos)
          << "unescaped '" << c << "' in " << lit;
    }
  }
}

TEST(GnuplotString, LongTextIsCutAtACharacterBoundary) {
  const std::string text = std::string(199, 'a') + "\xCE\xB1" + std::string(50, 'b');
  const std::string lit = gnuplot_string(text, 200);
  EXPECT_EQ(lit, "\"" + std::string(199, 'a') + "...\"");
}

TEST(GnuplotString, GnuplotReadsBackExactlyTheTextAndRunsNothing) {
  const fs::path gnuplot = output::find_gnuplot();
  if (gnuplot.empty()) GTEST_SKIP() << "gnuplot is not installed";
  test::TempDir dir;
  std::vector<output::GnuplotJob> jobs;
  const std::vector<std::string>& texts = hostile();
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::string script = "print_" + std::to_string(i) + ".gp";
    const std::string out = "out_" + std::to_string(i) + ".txt";
    std::ofstream(dir.path() / script) << "set print " << gnuplot_string(out) << "\nprint "
                                       << gnuplot_string(texts[i]) << "\nset print\n";
    jobs.push_back({script, out});
  }
  const auto outcomes = output::run_gnuplot(gnuplot, dir.path(), jobs, std::chrono::seconds(60));
  for (std::size_t i = 0; i < texts.size(); ++i) {
    ASSERT_TRUE(outcomes[i].ok) << outcomes[i].message;
    std::string printed = test::read_file(dir.path() / jobs[i].output);
    ASSERT_FALSE(printed.empty());
    printed.pop_back();  // print's newline.
    EXPECT_EQ(printed, shown(texts[i]));
  }
  for (const auto& e : fs::directory_iterator(dir.path())) {
    EXPECT_NE(e.path().filename().string().rfind("pwned", 0), 0u) << e.path();
  }
}

// The lines of a gnuplot_title() literal, as gnuplot shows them (escapes read back).
std::vector<std::string> title_lines(const std::string& literal) {
  std::vector<std::string> lines(1);
  for (std::size_t i = 1; i + 1 < literal.size(); ++i) {
    if (literal[i] == '\\' && literal[i + 1] == 'n') {
      lines.emplace_back();
      ++i;
    } else if (literal[i] == '\\') {
      lines.back() += static_cast<char>(std::stoi(literal.substr(i + 1, 3), nullptr, 8));
      i += 3;
    } else {
      lines.back() += literal[i];
    }
  }
  return lines;
}

TEST(GnuplotTitle, EachPartStartsALineAndLongOnesBreakAtSpaces) {
  const std::string text = "smc montecarlo: a title of many words that runs past the width";
  const std::vector<std::string> lines =
      title_lines(output::gnuplot_title({text, "40 samples"}, 24));
  EXPECT_EQ(lines, (std::vector<std::string>{"smc montecarlo: a title", "of many words that runs",
                                             "past the width", "40 samples"}));
  for (const std::string& line : lines) EXPECT_LE(line.size(), 24u);
  // What fits is one line, joined when a joiner is given, else a line per part.
  EXPECT_EQ(output::gnuplot_title({"Example 2", "states"}, 40, 4, ": "),
            gnuplot_string("Example 2: states"));
  EXPECT_EQ(title_lines(output::gnuplot_title({"Example 2", "states"}, 40)),
            (std::vector<std::string>{"Example 2", "states"}));
  // A word longer than a line is split; hostile text stays data.
  EXPECT_EQ(title_lines(output::gnuplot_title({std::string(30, 'x') + "\" `x`"}, 20)),
            (std::vector<std::string>{std::string(20, 'x'), std::string(10, 'x') + "\" `x`"}));
}

TEST(GnuplotTitle, WhatDoesNotFitIsCutAndTheLastPartKeepsItsLine) {
  std::string huge;
  while (huge.size() < 10'000'000) huge += "word \xCE\xB1 ";  // α: two bytes.
  const std::string literal = output::gnuplot_title({huge, "what the figure shows"}, 88, 4);
  // Bounded by the lines and the escapes, whatever the title's size.
  EXPECT_LE(literal.size(), 4u * 88u * 4u + 2u + 2u * 3u);
  const std::vector<std::string> lines = title_lines(literal);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines.back(), "what the figure shows");
  EXPECT_TRUE(lines[2].ends_with("...")) << lines[2];
  for (const std::string& line : lines) {
    EXPECT_LE(line.size(), 88u);
    // No UTF-8 sequence split: every lead byte of α is followed by its continuation.
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (static_cast<unsigned char>(line[i]) == 0xCE) {
        ASSERT_LT(i + 1, line.size()) << line;
        EXPECT_EQ(static_cast<unsigned char>(line[i + 1]), 0xB1) << line;
      }
    }
  }
  EXPECT_EQ(lines[0].substr(0, 5), "word ");
}

TEST(Palette, ColoursAreTheStopsInterpolatedAndTextReadsOnEach) {
  const output::Palette p{{0.0, 0xffffcc}, {0.5, 0xfd8d3c}, {1.0, 0x800026}};
  EXPECT_EQ(output::palette_colour(p, 0.0), 0xffffccu);
  EXPECT_EQ(output::palette_colour(p, 1.0), 0x800026u);
  EXPECT_EQ(output::palette_colour(p, 0.5), 0xfd8d3cu);
  EXPECT_EQ(output::palette_colour(p, 2.0), 0x800026u);  // Clamped.
  // Halfway from #fd8d3c to #800026: (253+128)/2 = 190.5, (141+0)/2 = 70.5, (60+38)/2 = 49.
  const output::Rgb mid = output::palette_colour(p, 0.75);
  EXPECT_NEAR(static_cast<double>(mid >> 16), 190.5, 0.51);
  EXPECT_NEAR(static_cast<double>((mid >> 8) & 0xFF), 70.5, 0.51);
  EXPECT_EQ(mid & 0xFF, 49u);
  // WCAG luminance: white 1, black 0, mid grey #808080 ((0.5020+0.055)/1.055)^2.4 = 0.2159.
  EXPECT_DOUBLE_EQ(output::relative_luminance(0xFFFFFF), 1.0);
  EXPECT_DOUBLE_EQ(output::relative_luminance(0x000000), 0.0);
  EXPECT_NEAR(output::relative_luminance(0x808080), 0.2159, 1e-4);
  // #800026: 0.2126 · 0.2159 + 0.0722 · 0.0194 = 0.0473: dark, white text. #ffffcc: black.
  EXPECT_NEAR(output::relative_luminance(0x800026), 0.0473, 1e-4);
  EXPECT_EQ(output::text_colour_on(0x800026), 0xFFFFFFu);
  EXPECT_EQ(output::text_colour_on(0xffffcc), 0x000000u);
  EXPECT_EQ(output::text_colour_on(0xfd8d3c), 0x000000u);  // Light orange: 0.40.
}

TEST(RunGnuplot, FailuresAndHangsAreReportedNotThrown) {
  const fs::path gnuplot = output::find_gnuplot();
  if (gnuplot.empty()) GTEST_SKIP() << "gnuplot is not installed";
  test::TempDir dir;
  std::ofstream(dir.path() / "bad.gp") << "plot 'no_such_file.csv' using 1:2\n";
  std::ofstream(dir.path() / "hang.gp") << "pause 30\n";
  const auto outcomes =
      output::run_gnuplot(gnuplot, dir.path(), {{"bad.gp", "bad.png"}, {"hang.gp", "hang.png"}},
                          std::chrono::milliseconds(1500));
  EXPECT_FALSE(outcomes[0].ok);
  EXPECT_NE(outcomes[0].message.find("no_such_file"), std::string::npos) << outcomes[0].message;
  EXPECT_FALSE(outcomes[1].ok);
  EXPECT_NE(outcomes[1].message.find("did not finish"), std::string::npos) << outcomes[1].message;
}

}  // namespace gnuplot_test
}  // namespace
}  // namespace smc
