// edit_toml (report/toml_edit.h): the user's text with only the changed values edited, each
// case of where a value can stand in TOML, checked against the text written out by hand and
// read back by toml++ itself.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/compose/toml_text.h>
#include <smc/report/toml_edit.h>
#include <cmath>
#include <string>
#include <vector>

namespace smc {
namespace {
namespace toml_edit_test {

using ::testing::HasSubstr;

// The keys the editor asked notes for, and its result, which must read back as `target`
// (compared by toml++'s own operator==, not the editor's).
struct Edited {
  std::string text;
  std::vector<std::string> keys;
};

Edited edit(const std::string& text, const std::string& target) {
  Edited e;
  const toml::table want = toml::parse(target);
  e.text = report::edit_toml(text, want, [&](const std::string& key) {
    e.keys.push_back(key);
    return "n";
  });
  const toml::table again = toml::parse(e.text);
  EXPECT_TRUE(again == want) << e.text;
  return e;
}

TEST(TomlEdit, AnUnchangedDocumentIsReturnedByteForByte) {
  const std::string text = "# gains\r\n[reaching]\r\n  rho = 10   # robust\r\n";
  EXPECT_EQ(edit(text, text).text, text);
}

TEST(TomlEdit, AKeyValueKeepsItsIndentationAndCommentAndOnlyItsValueChanges) {
  const Edited e = edit("# my gains\n[reaching]\n  rho = 10   # robust gain\n  eta = 1\n",
                        "[reaching]\nrho = 3.25\neta = 1\n");
  EXPECT_EQ(e.text,
            "# my gains\n[reaching]\n  rho = 3.25   # robust gain  # n, was 10\n  eta = 1\n");
  EXPECT_EQ(e.keys, std::vector<std::string>{"reaching.rho"});
}

TEST(TomlEdit, ADottedKeyAndAKeyOfAnInlineTableAreEditedWhereTheyStand) {
  const Edited e = edit("reaching.rho = 5\nsmoothing = { delta = 0.5, kind = \"tanh\" }  # layer\n",
                        "reaching.rho = 2.5\nsmoothing = { delta = 0.125, kind = \"tanh\" }\n");
  EXPECT_EQ(e.text,
            "reaching.rho = 2.5  # n, was 5\n"
            "smoothing = { delta = 0.125, kind = \"tanh\" }  # layer  # n, was 0.5\n");
}

TEST(TomlEdit, AnIntegerTunedToAWholeNumberStaysAFloat) {
  const Edited e = edit("rho = 5\n", "rho = 5.0\n");
  EXPECT_EQ(e.text, "rho = 5.0  # n, was 5\n");
  EXPECT_TRUE(toml::parse(e.text)["rho"].is_floating_point());
}

TEST(TomlEdit, OneElementOfAnArrayChangesAndTheNoteNamesIt) {
  const Edited e = edit("lambda = [1, 2]\n", "lambda = [1, 2.5]\n");
  EXPECT_EQ(e.text, "lambda = [1, 2.5]  # n, was 2\n");
  EXPECT_EQ(e.keys, std::vector<std::string>{"lambda[1]"});
}

TEST(TomlEdit, AMatrixOverSeveralLinesKeepsItsLayoutAndComments) {
  const Edited e = edit("Q = [\n  [1, 0],   # row 0\n  [0, 1],\n]\nnext = 1\n",
                        "Q = [[1, 0], [0, 4.0]]\nnext = 1\n");
  EXPECT_EQ(e.text, "Q = [\n  [1, 0],   # row 0\n  [0, 4.0],  # n, was 1\n]\nnext = 1\n");
  EXPECT_EQ(e.keys, std::vector<std::string>{"Q[1][1]"});
}

TEST(TomlEdit, AnArrayOfAnotherLengthSpreadOverLinesIsReplacedWhole) {
  const Edited e = edit("L = [\n  1,\n  2,\n]  # gains\nnext = 1\n", "L = [3.0]\nnext = 1\n");
  EXPECT_EQ(e.text, "L = [3.0]  # gains  # n, was [ 1, 2, ]\nnext = 1\n");
}

TEST(TomlEdit, AMultiLineStringIsReplacedWhole) {
  const Edited e = edit("desc = \"\"\"a\nb\"\"\"\nx = 1\n", "desc = \"c\"\nx = 1\n");
  EXPECT_EQ(e.text, "desc = \"c\"  # n, was \"\"\"a b\"\"\"\nx = 1\n");
}

TEST(TomlEdit, ColumnsAfterNonAsciiTextAreCodePoints) {
  const Edited e =
      edit("x = { name = \"Höhe\", rho = 5 }\n", "x = { name = \"Höhe\", rho = 6.5 }\n");
  EXPECT_EQ(e.text, "x = { name = \"Höhe\", rho = 6.5 }  # n, was 5\n");
}

TEST(TomlEdit, AnAbsentKeyGoesAfterTheLastKeyOfItsSectionWithItsIndentation) {
  const Edited e = edit("[reaching]\n  rho = 10\n\n# the next one\n[smoothing]\ndelta = 0.5\n",
                        "[reaching]\nrho = 10\neta = 0.25\n[smoothing]\ndelta = 0.5\n");
  EXPECT_EQ(e.text,
            "[reaching]\n  rho = 10\n  eta = 0.25  # n; not in the file before\n\n"
            "# the next one\n[smoothing]\ndelta = 0.5\n");
}

TEST(TomlEdit, AnAbsentTopLevelKeyGoesAfterTheLastTopLevelKeyOrTheOpeningComments) {
  const Edited e = edit("title = \"x\"\n\n[a]\nb = 1\n", "title = \"x\"\nseed = 3\n[a]\nb = 1\n");
  EXPECT_EQ(e.text, "title = \"x\"\nseed = 3  # n; not in the file before\n\n[a]\nb = 1\n");
  // With none, after the file's opening comments (its title), not above them.
  EXPECT_EQ(edit("# title\n\n# about a\n[a]\nb = 1\n", "seed = 3\n[a]\nb = 1\n").text,
            "# title\nseed = 3  # n; not in the file before\n\n# about a\n[a]\nb = 1\n");
}

TEST(TomlEdit, AnAbsentKeyOfAnInlineTableOrADottedTableJoinsIt) {
  const Edited e = edit("s = { a = 1 }\ne = {}\nr.x = 1\n[t]\n",
                        "s = { a = 1, b = 2 }\ne = { c = 3 }\nr = { x = 1, y = 2 }\n[t]\n");
  EXPECT_EQ(e.text,
            "s = { a = 1, b = 2 }  # n; not in the file before\n"
            "e = { c = 3 }  # n; not in the file before\n"
            "r.x = 1\nr.y = 2  # n; not in the file before\n[t]\n");
}

TEST(TomlEdit, AnAbsentTableIsAppendedAndAnImplicitOneGetsItsHeader) {
  // [plant.params] creates [plant] without writing it: its new key needs a [plant] header.
  const Edited e = edit("[plant.params]\nm = 1",
                        "[plant]\nplugin = \"linear\"\n[plant.params]\n"
                        "m = 1\n[simulation]\ndt = 0.001\n"
                        "noise = { seed = 5 }\n");
  EXPECT_EQ(e.text,
            "[plant.params]\nm = 1\n\n[plant]\nplugin = \"linear\"  # n; not in the file before\n"
            "\n[simulation]\ndt = 0.001  # n; not in the file before\n"
            "noise.seed = 5  # n; not in the file before\n");
}

TEST(TomlEdit, ARemovedKeyIsCommentedOutOverEachOfItsLines) {
  const Edited e = edit("rho = 10\nlambda = [1,\n  2]  # old\nx = 1\n", "rho = 10\nx = 1\n");
  EXPECT_EQ(e.text, "rho = 10\n# lambda = [1,\n#   2]  # old  # n\nx = 1\n");
  EXPECT_EQ(e.keys, std::vector<std::string>{"lambda"});
}

TEST(TomlEdit, CrlfLineEndingsAndAByteOrderMarkAreKept) {
  const Edited e = edit(
      "\xEF\xBB\xBF"
      "a = 1\r\n[t]\r\n  b = [\r\n   1,\r\n   2]\r\n",
      "a = 2\n[t]\nb = [1, 3]\nc = \"z\"\n[u]\nv = 1\n");
  EXPECT_EQ(e.text,
            "\xEF\xBB\xBF"
            "a = 2  # n, was 1\r\n[t]\r\n  b = [\r\n   1,\r\n   3]  # n, was 2\r\n"
            "  c = \"z\"  # n; not in the file before\r\n\r\n[u]\r\nv = 1  # n; not in the file "
            "before\r\n");
}

TEST(TomlEdit, WhatCannotBeEditedInPlaceIsRefusedByName) {
  const toml::table value = toml::parse("a = 3\n");
  const report::TomlNote none;
  try {
    (void)report::edit_toml("[a]\nb = 1\n", value, none);
    ADD_FAILURE() << "a table replaced by a value was edited";
  } catch (const report::TomlEditError& e) {
    EXPECT_THAT(e.what(), HasSubstr("a is a table in the file"));
  }
  try {
    (void)report::edit_toml("x = { a = 1, b = 2 }\n", toml::parse("x = { a = 1 }"), none);
    ADD_FAILURE() << "a key removed from an inline table was edited";
  } catch (const report::TomlEditError& e) {
    EXPECT_THAT(e.what(), HasSubstr("x.b is removed"));
  }
  EXPECT_THROW((void)report::edit_toml("a = [\n", value, none), report::TomlEditError);
}

TEST(TomlText, ValuesAreWrittenAsTomlThatReadsBackExactly) {
  const toml::table t = toml::parse(
      "f = [0.1, 5.0, 1e300, -0.0, 3.141592653589793]\ni = -7\ns = \"a\\\"b\\\\c\\nü\\u0001\"\n"
      "b = true\nd = 2020-01-02\nt = { \"a b\" = 1, c = [] }\n");
  std::string text;
  for (const auto& [k, v] : t) {
    text += compose::toml_key_text(k.str()) + " = " + compose::toml_value_text(v) + "\n";
  }
  EXPECT_TRUE(toml::parse(text) == t) << text;
  EXPECT_THAT(text, HasSubstr("f = [0.1, 5.0, 1e+300, -0.0, 3.141592653589793]"));
  EXPECT_THAT(text, HasSubstr("t = { \"a b\" = 1, c = [] }"));
  EXPECT_TRUE(std::signbit(*toml::parse(text)["f"][3].value<double>()));
}

}  // namespace toml_edit_test
}  // namespace
}  // namespace smc
