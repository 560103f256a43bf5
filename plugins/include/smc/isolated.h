#pragma once
/// @file isolated.h
/// Runs plugin code in a child process, so that a library that crashes or hangs (an abort()
/// in a static initializer, a segmentation fault, an endless loop) cannot take the caller
/// down. Used by the plugin listing and `smc plugins --check`; loading for a design or a
/// simulation stays in-process.

#include <chrono>
#include <functional>
#include <string>

namespace smc {

/// What became of an isolated call.
struct IsolatedResult {
  bool completed = false;  ///< The child ran `work` to its end, or `work` threw.
  bool threw = false;      ///< `work` threw; `output` is the exception's what().
  std::string output;      ///< What `work` returned, or what it threw.
  std::string failure;     ///< Why the child did not complete, e.g. "killed by SIGABRT".
};

/// Forks; the child runs `work`, sends its result back through a pipe and exits with _exit()
/// (no destructors, no atexit handlers of plugin code). The parent reads the result and
/// reaps the child. A child still running after `timeout` is killed.
/// Call it only while the process has one thread: fork() copies just the calling one.
/// @throws Error if no child process can be created.
IsolatedResult run_isolated(const std::function<std::string()>& work,
                            std::chrono::milliseconds timeout = std::chrono::seconds(20));

/// "SIGSEGV (Segmentation fault)" for a signal number.
std::string signal_name(int signal);

}  // namespace smc
