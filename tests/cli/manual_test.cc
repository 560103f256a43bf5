// The manual keeps up with the code: its component reference (docs/reference/components.md) is
// exactly what `smc components --markdown` prints, so a new law, designer, smoothing, signal or
// integrator, or a changed parameter, needs only the page regenerated, and a stale page fails
// here with the command that regenerates it. The configuration reference links it.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include <support/run_command.h>

namespace smc {
namespace {
namespace manual_test {

std::string read_page(const std::string& page) {
  std::ifstream in(std::string(SMC_DOCS_DIR) + "/" + page, std::ios::binary);
  EXPECT_TRUE(in.good()) << "docs/" << page;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The first line where `a` and `b` differ, for the message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream in_a(a), in_b(b);
  std::string line_a, line_b;
  for (int n = 1;; ++n) {
    const bool more_a = static_cast<bool>(std::getline(in_a, line_a));
    const bool more_b = static_cast<bool>(std::getline(in_b, line_b));
    if (!more_a && !more_b) return "(they differ in line endings only)";
    if (!more_a || !more_b || line_a != line_b) {
      return "line " + std::to_string(n) + ":\n  docs:    " + (more_a ? line_a : "(end)") +
             "\n  command: " + (more_b ? line_b : "(end)");
    }
  }
}

TEST(Manual, ComponentReferenceIsGenerated) {
  const test::CommandResult r = test::run_smc("components --markdown");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = read_page("reference/components.md");
  EXPECT_TRUE(page == r.out)
      << "docs/reference/components.md is not the output of `smc components --markdown` ("
      << first_difference(page, r.out)
      << ")\nregenerate it from the repository root with\n"
         "  build/bin/smc components --markdown > docs/reference/components.md\nand commit it";
}

TEST(Manual, ComponentReferenceNamesEveryComponentAndParameter) {
  const test::CommandResult json = test::run_smc("components --json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const test::CommandResult markdown = test::run_smc("components --markdown");
  ASSERT_EQ(markdown.exit_code, 0) << markdown.err;
  const nlohmann::json components = nlohmann::json::parse(json.out);
  std::size_t members = 0;
  for (const auto& family : components["families"]) {
    for (const auto& member : family["members"]) {
      ++members;
      const std::string name = member["name"].get<std::string>();
      const std::size_t at = markdown.out.find("\n### `" + name + "`\n");
      ASSERT_NE(at, std::string::npos) << name << " has no section";
      const std::size_t end = markdown.out.find("\n#", at + 1);
      const std::string section = markdown.out.substr(at, end - at);
      for (const auto& parameter : member["parameters"]) {
        const std::string p = parameter["name"].get<std::string>();
        EXPECT_NE(section.find("\n| `" + p + "` |"), std::string::npos)
            << "parameter '" << p << "' of '" << name << "' has no row";
      }
    }
  }
  EXPECT_GE(members, 15u);  // designers, laws, smoothings, signals, integrators
}

TEST(Manual, ConfigurationReferenceLinksTheComponentReference) {
  EXPECT_THAT(read_page("configuration.md"), testing::HasSubstr("](reference/components.md)"));
}

}  // namespace manual_test
}  // namespace
}  // namespace smc
