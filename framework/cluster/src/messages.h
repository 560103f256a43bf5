#pragma once
// The messages of MpiRunner between rank 0 and the others, and the evaluation of a chunk:
// shared by the leader's side (mpi_runner.cc) and the others' (mpi_serve.cc).

#include <mpi.h>
#include <smc/base/runner.h>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <list>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace smc::cluster::detail {

enum Tag : int { kAssign = 1, kResult = 2, kReady = 3 };
// How often a rank with nothing to do looks for messages: short against a chunk (tens of
// ms), cheap against a core. Rank 0's main thread, whose own share runs beside it, wakes
// at once for its results and otherwise every kLeaderPoll: the others hold a chunk in hand,
// so a late refill costs them nothing, and each wake-up takes a core from a task.
constexpr auto kPoll = std::chrono::microseconds(200);
constexpr auto kLeaderPoll = std::chrono::milliseconds(1);

/// The size of `bytes` as an MPI count. @throws Error above INT_MAX, with the fix.
int message_size(const std::string& bytes);
/// A blocking send, for messages below the eager limit (kReady).
void send(const std::string& bytes, int to, Tag tag);
/// A waiting message from `from` (MPI_ANY_SOURCE for any), received whole; none if none waits.
std::optional<std::string> try_receive(int from, int& source, int& tag);

/// Messages on their way (MPI_Isend), kept until sent: a rank that sends this way never
/// blocks, nor spins, waiting for the other side to take a message above the eager limit.
class Outbox {
 public:
  void post(std::string bytes, int to, Tag tag);
  /// Forgets the messages that are sent; true when none is left.
  bool reap();

 private:
  std::list<std::pair<MPI_Request, std::string>> sending_;
};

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

/// A thread of its own that evaluates the chunks handed to it, in order, `threads` tasks at
/// a time, while the thread that made it communicates.
class ChunkThread {
 public:
  struct Chunk {
    std::uint64_t id = 0;  ///< The map it belongs to (rank 0's count).
    std::size_t first = 0;
    std::vector<std::string> inputs;
  };
  ChunkThread(const Runner::Task& task, std::size_t threads, const std::atomic<bool>* stop);
  ~ChunkThread();  ///< Drops the chunks not started and waits for the one running.
  ChunkThread(const ChunkThread&) = delete;
  ChunkThread& operator=(const ChunkThread&) = delete;

  void push(Chunk chunk);
  /// Every chunk finished so far with its results, waiting up to `timeout` when none is.
  std::vector<std::pair<Chunk, Done>> take(std::chrono::microseconds timeout);

 private:
  void run();
  const Runner::Task& task_;
  std::size_t threads_;
  const std::atomic<bool>* stop_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Chunk> queue_;
  std::vector<std::pair<Chunk, Done>> done_;
  bool quit_ = false;
  std::thread thread_;  // Last: it starts once everything above is made.
};

}  // namespace smc::cluster::detail
