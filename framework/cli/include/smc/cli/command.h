#pragma once
/// @file command.h
/// The `smc` tool is a table of commands: each file of framework/cli/commands/ defines one,
/// and CMake lists them (cmake/SmcComponents.cmake), so adding a command is adding its file.
/// A command parses its options and calls compose; it holds no policy of its own.

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <smc/output/atomic_write.h>

namespace smc::cli {

/// What `run` returns when the command did its work.
inline constexpr int kOk = 0;
/// What `run` returns when a command's verdict is negative (a plugin check failed).
inline constexpr int kFailed = 1;
/// Exit status of a simulation that did not complete (diverged, or the plant failed): a result,
/// not an error.
inline constexpr int kUnstable = 4;
/// Exit status of a simulation that completed but did not settle or missed a [requirements]
/// bound.
inline constexpr int kNotPassed = 5;
/// Exit status of a command stopped by SIGINT (Ctrl-C) that wrote what it had, marked
/// incomplete (128 + SIGINT, as shells report it).
inline constexpr int kInterrupted = 130;

/// One subcommand of `smc`.
struct Command {
  std::string name;     ///< As typed: `smc <name>`.
  std::string summary;  ///< One line for `smc --help`.
  /// Adds the command's arguments and options to its subcommand `app`, and returns what runs
  /// the command once the line is parsed. The runner returns the exit status and may throw
  /// smc::Error, which `main` prints as "smc: error: ..." with status 1.
  std::function<std::function<int()>(CLI::App& app)> attach;
  /// Spreads its evaluations over the ranks of mpirun or srun (a study: montecarlo, compare,
  /// tune). `main` refuses to run any other command on several ranks.
  bool spreads_over_ranks = false;
};

/// Whether a command spreads over ranks (make_command's last argument).
enum class Ranks { kOne, kSpread };

/// The usual command: its arguments are one `Args` value, which `options` binds to the
/// subcommand's options and `run` reads once the line is parsed; `ranks` says whether it
/// spreads over the ranks of mpirun or srun.
template <typename Args>
Command make_command(std::string name, std::string summary, void (*options)(CLI::App&, Args&),
                     int (*run)(const Args&), Ranks ranks = Ranks::kOne) {
  return {std::move(name), std::move(summary),
          [options, run](CLI::App& app) {
            auto args = std::make_shared<Args>();
            options(app, *args);
            return std::function<int()>([args, run] { return run(*args); });
          },
          ranks == Ranks::kSpread};
}

/// The configuration edits of every command that reads a configuration: `--set KEY=VALUE` and
/// `--unset KEY`, repeatable (the unsets are applied first).
inline void add_config_edits(CLI::App& app, std::vector<std::string>& sets,
                             std::vector<std::string>& unsets) {
  app.add_option("--set", sets,
                 "Override a configuration key, e.g. --set reaching.rho=5 (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--unset", unsets,
                 "Remove a configuration key, e.g. --unset reaching.lambda (repeatable)")
      ->allow_extra_args(false);
}

/// Prints `text` on standard output, or writes it atomically to `output` (`-o FILE`) when given.
/// @throws Error when the file cannot be written (nothing is left half-written).
inline void print_or_write(const std::string& text, const std::string& output) {
  if (output.empty()) {
    std::cout << text;
  } else {
    output::atomic_write(output, text);
  }
}

/// Every command, in the order of their file names.
const std::vector<Command>& commands();

}  // namespace smc::cli
