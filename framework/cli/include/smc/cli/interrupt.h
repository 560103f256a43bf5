#pragma once
/// @file interrupt.h
/// Ctrl-C for the long studies (tune, compare, montecarlo): the first SIGINT (or SIGTERM, as
/// mpirun sends when a rank is lost) sets a flag the study polls, so that what is done so far
/// is written, marked incomplete; a second one ends the process at once with kInterrupted.

#include <smc/cli/command.h>
#include <atomic>
#include <csignal>
#include <cstdlib>

namespace smc::cli {

/// Set by the first SIGINT or SIGTERM while an InterruptGuard lives.
inline std::atomic<bool> interrupted{false};

/// SIGINT handler: the first sets `interrupted`, a second exits with kInterrupted.
inline void on_interrupt(int) {
  if (interrupted.exchange(true)) std::_Exit(kInterrupted);
}

/// Installs on_interrupt() (clearing `interrupted`) for its lifetime; the previous handler
/// comes back after.
class InterruptGuard {
 public:
  InterruptGuard()
      : previous_(std::signal(SIGINT, on_interrupt)),
        previous_term_(std::signal(SIGTERM, on_interrupt)) {
    interrupted = false;
  }
  ~InterruptGuard() {
    std::signal(SIGINT, previous_);
    std::signal(SIGTERM, previous_term_);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  void (*previous_)(int);
  void (*previous_term_)(int);
};

}  // namespace smc::cli
