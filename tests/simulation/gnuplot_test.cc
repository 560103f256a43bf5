// gnuplot_string() against gnuplot itself: whatever the text, gnuplot reads the literal back as
// exactly that text, and nothing in it runs.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <smc/compose/gnuplot.h>
#include "support/run_command.h"

namespace smc {
namespace {
namespace gnuplot_test {

namespace fs = std::filesystem;
using compose::gnuplot_string;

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
  const fs::path gnuplot = compose::find_gnuplot();
  if (gnuplot.empty()) GTEST_SKIP() << "gnuplot is not installed";
  test::TempDir dir;
  std::vector<compose::GnuplotJob> jobs;
  const std::vector<std::string>& texts = hostile();
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::string script = "print_" + std::to_string(i) + ".gp";
    const std::string out = "out_" + std::to_string(i) + ".txt";
    std::ofstream(dir.path() / script) << "set print " << gnuplot_string(out) << "\nprint "
                                       << gnuplot_string(texts[i]) << "\nset print\n";
    jobs.push_back({script, out});
  }
  const auto outcomes = compose::run_gnuplot(gnuplot, dir.path(), jobs, std::chrono::seconds(60));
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

TEST(RunGnuplot, FailuresAndHangsAreReportedNotThrown) {
  const fs::path gnuplot = compose::find_gnuplot();
  if (gnuplot.empty()) GTEST_SKIP() << "gnuplot is not installed";
  test::TempDir dir;
  std::ofstream(dir.path() / "bad.gp") << "plot 'no_such_file.csv' using 1:2\n";
  std::ofstream(dir.path() / "hang.gp") << "pause 30\n";
  const auto outcomes =
      compose::run_gnuplot(gnuplot, dir.path(), {{"bad.gp", "bad.png"}, {"hang.gp", "hang.png"}},
                           std::chrono::milliseconds(1500));
  EXPECT_FALSE(outcomes[0].ok);
  EXPECT_NE(outcomes[0].message.find("no_such_file"), std::string::npos) << outcomes[0].message;
  EXPECT_FALSE(outcomes[1].ok);
  EXPECT_NE(outcomes[1].message.find("did not finish"), std::string::npos) << outcomes[1].message;
}

}  // namespace gnuplot_test
}  // namespace
}  // namespace smc
