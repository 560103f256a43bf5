// atomic_write.cc: a file is replaced whole or not at all, and no temporary is left behind
// (atomic_write.h).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/output/atomic_write.h>

#include "support/expect.h"
#include "support/run_command.h"

namespace smc {
namespace {
namespace output_atomic_write_test {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(OutputAtomicWrite, WritesTheWholeContentAndLeavesNoTemporary) {
  test::TempDir tmp;
  const fs::path file = tmp.path() / "summary.json";
  std::string content(1 << 20, 'x');  // Larger than one write() need take.
  content += "\nend\n";
  output::atomic_write(file, content);
  EXPECT_EQ(test::read_file(file), content);
  EXPECT_EQ(names_in(tmp.path()), std::vector<std::string>{"summary.json"});
  // Readable by others, as any result file.
  EXPECT_NE(fs::status(file).permissions() & fs::perms::others_read, fs::perms::none);
}

TEST(OutputAtomicWrite, ReplacesAnOldFileWhole) {
  test::TempDir tmp;
  const fs::path file = tmp.write("table.csv", "old,longer,content\n1,2,3\n");
  output::atomic_write(file, "new\n");
  EXPECT_EQ(test::read_file(file), "new\n");
  output::atomic_write(file, "");
  EXPECT_EQ(test::read_file(file), "");
  EXPECT_EQ(names_in(tmp.path()), std::vector<std::string>{"table.csv"});
}

TEST(OutputAtomicWrite, AMissingFolderIsRefusedNamingItAndNothingIsCreated) {
  test::TempDir tmp;
  const fs::path file = tmp.path() / "absent" / "x.txt";
  const std::string message = test::message_of([&] { output::atomic_write(file, "x"); });
  EXPECT_THAT(message, HasSubstr((tmp.path() / "absent").string()));
  EXPECT_THAT(message, HasSubstr("does not exist"));
  EXPECT_FALSE(fs::exists(tmp.path() / "absent"));
  EXPECT_THROW(output::atomic_write(file, "x"), Error);
}

TEST(OutputAtomicWrite, AFolderThatCannotBeWrittenIsRefusedNamingIt) {
  // /proc refuses new files even to root, unlike a folder without write permission.
  const fs::path file = "/proc/smc_atomic_write_test.txt";
  const std::string message = test::message_of([&] { output::atomic_write(file, "x"); });
  EXPECT_THAT(message, HasSubstr("cannot write"));
  EXPECT_THAT(message, HasSubstr("/proc"));
  EXPECT_FALSE(fs::exists(file));
}

TEST(OutputAtomicWrite, ATargetThatIsAFolderIsLeftAsItWasWithoutTemporaries) {
  test::TempDir tmp;
  fs::create_directory(tmp.path() / "dir");
  tmp.write("dir/inside.txt", "kept");
  const std::string message =
      test::message_of([&] { output::atomic_write(tmp.path() / "dir", "x"); });
  EXPECT_THAT(message, HasSubstr((tmp.path() / "dir").string()));
  EXPECT_EQ(test::read_file(tmp.path() / "dir" / "inside.txt"), "kept");
  EXPECT_EQ(names_in(tmp.path()), std::vector<std::string>{"dir"});
}

TEST(OutputAtomicWrite, ConcurrentReadersSeeTheOldOrTheNewContent) {
  test::TempDir tmp;
  const fs::path file = tmp.path() / "f.txt";
  const std::string a(200000, 'a');
  const std::string b(300000, 'b');
  output::atomic_write(file, a);
  std::atomic<bool> done{false};
  std::atomic<int> torn{0};
  std::thread reader([&] {
    while (!done) {
      const std::string seen = test::read_file(file);
      if (seen != a && seen != b) ++torn;
    }
  });
  for (int i = 0; i < 20; ++i) output::atomic_write(file, i % 2 == 0 ? b : a);
  done = true;
  reader.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(names_in(tmp.path()), std::vector<std::string>{"f.txt"});
}

}  // namespace output_atomic_write_test
}  // namespace
}  // namespace smc
