// new_plant.cc: `smc new-plant NAME [DIR]`, a fresh renamed copy of plugins/template
// (new_plant.h).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/report/new_plant.h>

#include "support/expect.h"
#include "support/run_command.h"

namespace smc {
namespace {
namespace report_new_plant_test {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

const fs::path kTemplate = fs::path(SMC_PROJECT_DIR) / "plugins" / "template";

// Every file of the template, relative to it.
std::vector<std::string> template_files() {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(kTemplate)) {
    if (e.is_regular_file()) out.push_back(fs::relative(e.path(), kTemplate).string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string renamed(std::string file) {
  const std::string from = "mass_spring_damper";
  for (auto at = file.find(from); at != std::string::npos; at = file.find(from)) {
    file.replace(at, from.size(), "quad_tank");
  }
  return file;
}

TEST(ReportNewPlant, EveryTemplateFileIsWrittenRenamed) {
  test::TempDir tmp;
  const fs::path dir = tmp.path() / "quad";
  std::vector<std::string> written = report::new_plant("quad_tank", dir);
  std::sort(written.begin(), written.end());
  std::vector<std::string> expected;
  for (const std::string& f : template_files()) expected.push_back(renamed(f));
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(written, expected);
  for (const std::string& f : written) {
    ASSERT_TRUE(fs::is_regular_file(dir / f)) << f;
    const std::string text = test::read_file(dir / f);
    EXPECT_THAT(text, Not(HasSubstr("mass_spring_damper"))) << f;
    EXPECT_THAT(text, Not(HasSubstr("MassSpringDamper"))) << f;
  }
  EXPECT_THAT(test::read_file(dir / "quad_tank.cc"), HasSubstr("QuadTank"));
  EXPECT_THAT(test::read_file(dir / "quad_tank.cc"), HasSubstr("quad_tank"));
}

TEST(ReportNewPlant, ANameThatIsNotALowerCaseIdentifierIsRefused) {
  test::TempDir tmp;
  for (const char* bad : {"QuadTank", "1tank", "quad-tank", "", "_x", "a b"}) {
    const std::string message =
        test::message_of([&] { (void)report::new_plant(bad, tmp.path() / "x"); });
    EXPECT_THAT(message, HasSubstr("'" + std::string(bad) + "'")) << bad;
    EXPECT_FALSE(fs::exists(tmp.path() / "x")) << bad;
  }
  EXPECT_NO_THROW((void)report::new_plant("a9_b", tmp.path() / "ok"));
}

TEST(ReportNewPlant, ANonEmptyFolderIsReplacedOnlyWithForce) {
  test::TempDir tmp;
  const fs::path dir = tmp.path() / "p";
  fs::create_directory(dir);
  tmp.write("p/mine.txt", "keep");
  const std::string message = test::message_of([&] { (void)report::new_plant("tank", dir); });
  EXPECT_THAT(message, HasSubstr(dir.string()));
  EXPECT_THAT(message, HasSubstr("--force"));
  EXPECT_EQ(test::read_file(dir / "mine.txt"), "keep");
  (void)report::new_plant("tank", dir, true);
  EXPECT_FALSE(fs::exists(dir / "mine.txt"));
  EXPECT_TRUE(fs::exists(dir / "tank.cc"));
}

}  // namespace report_new_plant_test
}  // namespace
}  // namespace smc
