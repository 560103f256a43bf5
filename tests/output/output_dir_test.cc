// output_dir.cc: output folders checked before anything is written (check_output_dir) and
// written whole or not at all (make_stage, write_staged, commit_stage), as output_dir.h
// states them.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <smc/base/error.h>
#include <smc/output/output_dir.h>

#include "support/expect.h"
#include "support/run_command.h"

namespace smc {
namespace {
namespace output_dir_test {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// Runs in `dir` as the working folder, then returns to the one before.
class InFolder {
 public:
  explicit InFolder(const fs::path& dir) : before_(fs::current_path()) { fs::current_path(dir); }
  ~InFolder() { fs::current_path(before_); }
  InFolder(const InFolder&) = delete;
  InFolder& operator=(const InFolder&) = delete;

 private:
  fs::path before_;
};

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(
      std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(OutputDir, AnAbsentOrEmptyFolderMayBeWritten) {
  test::TempDir tmp;
  EXPECT_NO_THROW(output::check_output_dir(tmp.path() / "absent", false));
  fs::create_directory(tmp.path() / "empty");
  EXPECT_NO_THROW(output::check_output_dir(tmp.path() / "empty", false));
}

TEST(OutputDir, ANonEmptyFolderNeedsForce) {
  test::TempDir tmp;
  tmp.write("old.txt", "x");
  const std::string message =
      test::message_of([&] { output::check_output_dir(tmp.path(), false); });
  EXPECT_THAT(message, HasSubstr(tmp.path().string()));
  EXPECT_THAT(message, HasSubstr("--force"));
  EXPECT_NO_THROW(output::check_output_dir(tmp.path(), true));
}

TEST(OutputDir, AFileIsNotAFolder) {
  test::TempDir tmp;
  const fs::path file = tmp.write("file.txt", "x");
  const std::string message = test::message_of([&] { output::check_output_dir(file, true); });
  EXPECT_THAT(message, HasSubstr(file.string()));
  EXPECT_THAT(message, HasSubstr("not a folder"));
}

TEST(OutputDir, TheWorkingFolderAndOneThatHoldsItAreRefusedEvenWithForce) {
  test::TempDir tmp;
  fs::create_directories(tmp.path() / "a" / "b");
  tmp.write("a/b/keep.txt", "x");
  InFolder in(tmp.path() / "a" / "b");
  for (const fs::path& dir : {fs::path("."), fs::path(".."), fs::path(tmp.path() / "a"),
                              fs::path(tmp.path() / "a" / "b/")}) {
    const std::string message = test::message_of([&] { output::check_output_dir(dir, true); });
    EXPECT_THAT(message, HasSubstr("'" + dir.string() + "'")) << dir;
    EXPECT_THAT(message, HasSubstr("working folder")) << dir;
  }
  // A sibling of the working folder is not refused for that reason.
  fs::create_directory(tmp.path() / "a" / "c");
  EXPECT_NO_THROW(output::check_output_dir(tmp.path() / "a" / "c", true));
}

TEST(OutputDir, WriteStagedPutsTheWholeFolderInPlace) {
  test::TempDir tmp;
  const fs::path dir = tmp.path() / "run";
  fs::path seen_stage;
  output::write_staged(dir, [&](const fs::path& stage) {
    seen_stage = stage;
    EXPECT_FALSE(fs::exists(dir));                      // Nothing is visible until the end.
    EXPECT_EQ(stage.parent_path(), dir.parent_path());  // Beside the target.
    std::ofstream(stage / "a.txt") << "A";
    fs::create_directory(stage / "sub");
    std::ofstream(stage / "sub" / "b.txt") << "B";
  });
  EXPECT_EQ(test::read_file(dir / "a.txt"), "A");
  EXPECT_EQ(test::read_file(dir / "sub" / "b.txt"), "B");
  EXPECT_FALSE(fs::exists(seen_stage));
  EXPECT_EQ(entries(tmp.path()), 1u);  // Only the run itself: no stage, no old copy.
}

TEST(OutputDir, AFailingFillLeavesTheOldFolderAndNoStage) {
  test::TempDir tmp;
  const fs::path dir = tmp.path() / "run";
  fs::create_directory(dir);
  std::ofstream(dir / "old.txt") << "old";
  EXPECT_THROW(output::write_staged(dir,
                                    [&](const fs::path& stage) {
                                      std::ofstream(stage / "new.txt") << "new";
                                      throw Error("the fill failed");
                                    }),
               Error);
  EXPECT_EQ(test::read_file(dir / "old.txt"), "old");
  EXPECT_FALSE(fs::exists(dir / "new.txt"));
  EXPECT_EQ(entries(tmp.path()), 1u);
}

TEST(OutputDir, CommitReplacesAnOldFolder) {
  test::TempDir tmp;
  const fs::path dir = tmp.path() / "run";
  fs::create_directory(dir);
  std::ofstream(dir / "old.txt") << "old";
  const fs::path stage = output::make_stage(dir);
  EXPECT_TRUE(fs::is_directory(stage));
  EXPECT_EQ(entries(stage), 0u);
  EXPECT_NE(stage, output::make_stage(dir));  // Fresh each time.
  std::ofstream(stage / "new.txt") << "new";
  output::commit_stage(stage, dir);
  EXPECT_EQ(test::read_file(dir / "new.txt"), "new");
  EXPECT_FALSE(fs::exists(dir / "old.txt"));
  EXPECT_FALSE(fs::exists(stage));
}

TEST(OutputDir, AStageWhoseParentCannotBeCreatedIsRefusedNamingIt) {
  const std::string message =
      test::message_of([] { (void)output::make_stage("/proc/smc_no/such/run"); });
  EXPECT_THAT(message, HasSubstr("/proc/smc_no"));
}

}  // namespace output_dir_test
}  // namespace
}  // namespace smc
