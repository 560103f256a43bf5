#include <smc/isolated.h>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <smc/base/error.h>

namespace smc {

namespace {

void write_all(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

}  // namespace

std::string signal_name(int signal) {
  const char* abbrev = sigabbrev_np(signal);
  const char* text = strsignal(signal);
  std::string name =
      abbrev != nullptr ? "SIG" + std::string(abbrev) : "signal " + std::to_string(signal);
  if (text != nullptr) name += std::string(" (") + text + ")";
  return name;
}

IsolatedResult run_isolated(const std::function<std::string()>& work,
                            std::chrono::milliseconds timeout) {
  int fds[2];
  if (::pipe(fds) != 0) throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(std::string("cannot start a child process: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    std::string result;
    try {
      result = "ok\n" + work();
    } catch (const std::exception& e) {
      result = std::string("ex\n") + e.what();
    } catch (...) {
      result = "ex\nan exception not derived from std::exception";
    }
    write_all(fds[1], result);
    ::close(fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  IsolatedResult r;
  std::string received;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool timed_out = false;
  char buffer[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      timed_out = ready == 0;
      break;
    }
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child closed its end (exited or crashed).
    received.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    r.failure = "did not finish within " + std::to_string(timeout.count() / 1000) +
                " s (it hangs) and was stopped";
  } else if (WIFSIGNALED(status)) {
    r.failure = "crashed: killed by " + signal_name(WTERMSIG(status));
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0 &&
             (received.rfind("ok\n", 0) == 0 || received.rfind("ex\n", 0) == 0)) {
    r.completed = true;
    r.threw = received[0] == 'e';
    r.output = received.substr(3);
  } else {
    r.failure = "exited with status " + std::to_string(WEXITSTATUS(status)) +
                " before it could report (does it call exit() while loading?)";
  }
  return r;
}

}  // namespace smc
