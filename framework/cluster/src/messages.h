#pragma once
// The messages of MpiRunner between rank 0 and the others, and the evaluation of a chunk:
// shared by the leader's side (mpi_runner.cc) and the others' (mpi_serve.cc).

#include <smc/base/runner.h>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <vector>

namespace smc::cluster::detail {

enum Tag : int { kAssign = 1, kResult = 2, kReady = 3 };
// How often an idle rank looks for messages: short against a chunk, cheap against a core.
constexpr auto kPoll = std::chrono::microseconds(200);

/// The size of `bytes` as an MPI count. @throws Error above INT_MAX, with the fix.
int message_size(const std::string& bytes);
/// A blocking send: only the ranks other than 0 use it (rank 0 receives whatever comes).
void send(const std::string& bytes, int to, Tag tag);
/// A waiting message from `from` (MPI_ANY_SOURCE for any), received whole; none if none waits.
std::optional<std::string> try_receive(int from, int& source, int& tag);

/// The kind of a task's exception, so that rank 0 rethrows the same type.
enum Kind : std::uint64_t { kError, kInvalidArgument, kConfigError, kOther };
Kind kind_of(const std::exception_ptr& e);
std::exception_ptr remote_error(std::uint64_t kind, const std::string& what);
std::string message_of(const std::exception_ptr& e);

/// The results of a chunk: done tasks first..first+results.size(), then (maybe) a failure.
struct Done {
  std::size_t first = 0;
  std::vector<std::string> results;
  std::exception_ptr error;  ///< The task at first + results.size() threw.
  bool skipped = false;      ///< A stop skipped the task at first + results.size().
};

/// Evaluates tasks [first, first + inputs.size()) on `threads` threads; results up to the
/// first that threw or was skipped.
Done evaluate(const Runner::Task& task, std::size_t first, const std::vector<std::string>& inputs,
              std::size_t threads, const std::atomic<bool>* stop);

}  // namespace smc::cluster::detail
