// progress.cc: the progress line (progress.h): nothing when standard error is not a terminal,
// nothing during the first two seconds, and on a terminal (a pseudo-terminal here) the bar with
// the share done, the count of the batch and the label, cleared by finish(). The two-second
// rule is real time: one test waits it out, once, for every case that needs it.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <smc/output/progress.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

namespace smc {
namespace {
namespace output_progress_test {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Standard error pointed at `fd` while it lives, restored after.
class Stderr {
 public:
  explicit Stderr(int fd) : saved_(::dup(STDERR_FILENO)) {
    std::fflush(stderr);
    ::dup2(fd, STDERR_FILENO);
  }
  ~Stderr() {
    std::fflush(stderr);
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
  }
  Stderr(const Stderr&) = delete;
  Stderr& operator=(const Stderr&) = delete;

 private:
  int saved_;
};

// A pseudo-terminal: its slave is a terminal for isatty(), its master reads what was written.
class Pty {
 public:
  Pty() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) return;
    slave_ = ::open(::ptsname(master_), O_RDWR | O_NOCTTY);
  }
  ~Pty() {
    if (slave_ >= 0) ::close(slave_);
    if (master_ >= 0) ::close(master_);
  }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  bool ok() const { return slave_ >= 0 && ::isatty(slave_) == 1; }
  int slave() const { return slave_; }
  // Everything written so far (waits up to 100 ms for the first byte).
  std::string read() const {
    std::string out;
    pollfd p{master_, POLLIN, 0};
    int wait = 100;
    while (::poll(&p, 1, wait) > 0 && (p.revents & POLLIN)) {
      char buffer[4096];
      const ssize_t n = ::read(master_, buffer, sizeof buffer);
      if (n <= 0) break;
      out.append(buffer, static_cast<std::size_t>(n));
      wait = 20;
    }
    return out;
  }

 private:
  int master_ = -1;
  int slave_ = -1;
};

std::string file_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("smc_progress_test_" + std::to_string(::getpid()) + "_" + name);
}

TEST(OutputProgress, TheFirstTwoSecondsAreSilentEvenOnATerminal) {
  Pty pty;
  ASSERT_TRUE(pty.ok()) << "no pseudo-terminal";
  {
    const Stderr on_pty(pty.slave());
    output::Progress progress("simulate", 3);
    for (int i = 0; i < 50; ++i) progress.update(1, 0.5, "run");
    progress.finish();
  }
  EXPECT_EQ(pty.read(), "");
}

TEST(OutputProgress, NothingWhenNotATerminalAndTheBarOnOne) {
  Pty pty;
  ASSERT_TRUE(pty.ok()) << "no pseudo-terminal";
  const std::filesystem::path file = temp_file("stderr");
  const int fd = ::open(file.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0600);
  ASSERT_GE(fd, 0);
  // Each Progress sees standard error as it is when made.
  std::optional<output::Progress> to_file;
  std::optional<output::Progress> batch;
  std::optional<output::Progress> single;
  {
    const Stderr on_file(fd);
    to_file.emplace("simulate", 2);
  }
  {
    const Stderr on_pty(pty.slave());
    batch.emplace("reproduce", 4);
    single.emplace("simulate", 1);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(2100));
  {
    // Past two seconds, but standard error (a file) is no terminal: nothing, even on finish.
    const Stderr on_file(fd);
    to_file->update(1, 0.5, "example2");
    to_file->finish();
    to_file.reset();
  }
  ::close(fd);
  EXPECT_EQ(file_text(file), "");
  std::filesystem::remove(file);

  const Stderr on_pty(pty.slave());
  // 1 of 4 done and the second half way: 37.5% → 38%, a bar of 11 of 30.
  batch->update(1, 0.5, "hold");
  const std::string line = pty.read();
  EXPECT_TRUE(contains(line, "reproduce [" + std::string(11, '#') + std::string(19, ' ') + "]"))
      << line;
  EXPECT_TRUE(contains(line, " 38%")) << line;
  EXPECT_TRUE(contains(line, " 1/4")) << line;
  EXPECT_TRUE(contains(line, " 2 s")) << line;
  EXPECT_TRUE(contains(line, "hold")) << line;
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;  // One line, redrawn in place.
  // Updates closer than 100 ms apart are not drawn.
  batch->update(2, 0.0, "hold");
  EXPECT_EQ(pty.read(), "");
  batch->finish();
  EXPECT_TRUE(contains(pty.read(), "\r\033[K"));
  // A single run shows its share without a count.
  single->update(0, 0.25, "");
  const std::string one = pty.read();
  EXPECT_TRUE(contains(one, "simulate [")) << one;
  EXPECT_TRUE(contains(one, " 25%")) << one;
  EXPECT_FALSE(contains(one, "/1")) << one;
  // Destruction clears what was drawn.
  single.reset();
  EXPECT_TRUE(contains(pty.read(), "\r\033[K"));
  // Nothing drawn since finish(): nothing to clear.
  batch.reset();
  EXPECT_EQ(pty.read(), "");
}

}  // namespace output_progress_test
}  // namespace
}  // namespace smc
