// The manual keeps up with the code: every component `smc components` lists, and each of its
// parameters, is documented in the configuration reference or the concepts (a line of
// docs/configuration.md or docs/concepts.md names the member and the parameter together), so
// a new law, designer, smoothing, signal or integrator cannot land undocumented.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <support/run_command.h>

namespace smc {
namespace {
namespace manual_test {

std::vector<std::string> manual_lines() {
  std::vector<std::string> lines;
  for (const char* page : {"configuration.md", "concepts.md"}) {
    std::ifstream in(std::string(SMC_DOCS_DIR) + "/" + page);
    EXPECT_TRUE(in.good()) << page;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  return lines;
}

bool names(const std::string& line, const std::string& word) {
  return std::regex_search(line, std::regex("(^|[^A-Za-z0-9_])" + word + "([^A-Za-z0-9_]|$)"));
}

TEST(Manual, DocumentsEveryComponentAndItsParameters) {
  const test::CommandResult r = test::run_smc("components --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json components = nlohmann::json::parse(r.out);
  const std::vector<std::string> lines = manual_lines();
  std::size_t members = 0;
  for (const auto& family : components["families"]) {
    for (const auto& member : family["members"]) {
      ++members;
      const std::string name = member["name"].get<std::string>();
      std::vector<std::string> with_name;
      for (const std::string& line : lines) {
        if (names(line, name)) with_name.push_back(line);
      }
      EXPECT_FALSE(with_name.empty())
          << family["family"] << " member '" << name << "' is not in the manual";
      for (const auto& parameter : member["parameters"]) {
        const std::string p = parameter["name"].get<std::string>();
        bool found = false;
        for (const std::string& line : with_name) found = found || names(line, p);
        EXPECT_TRUE(found) << "parameter '" << p << "' of " << family["family"] << " member '"
                           << name << "' is on no line of the manual that names '" << name << "'";
      }
    }
  }
  EXPECT_GE(members, 15u);  // designers, laws, smoothings, signals, integrators
}

}  // namespace manual_test
}  // namespace
}  // namespace smc
