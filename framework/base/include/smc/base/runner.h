#pragma once
/// @file runner.h
/// Where a study's independent evaluations run: threads of this process (ThreadRunner), or
/// the ranks of an MPI job (smc/cluster/mpi_runner.h). A task turns an index and the
/// leader's input into bytes (smc/base/bytes.h encodes them); results come back in index
/// order, so that what a study computes never depends on where its tasks ran.

#include <smc/base/export.h>
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>

namespace smc {

/// Runs tasks somewhere and hands their results back in order.
class SMC_API Runner {
 public:
  /// Evaluates task `index` with the input the leader made for it. Must be a pure function
  /// of (index, input) and of what every process prepared alike: a remote process runs its
  /// own copy of it.
  using Task = std::function<std::string(std::size_t index, const std::string& input)>;
  /// The input of task `index`, made where map() is called (empty when the index says all).
  using Input = std::function<std::string(std::size_t index)>;
  /// Receives the result of task `index`, on the thread that called map(), in index order.
  using Deliver = std::function<void(std::size_t index, std::string&& result)>;

  virtual ~Runner() = default;

  /// Evaluates task(i, input(i)) for every i in [first, last) and calls deliver(i, result)
  /// for i = first, first + 1, ... in order. Once `stop` is set no task starts; map() then
  /// returns false, having delivered a prefix of the range. `input` may be empty (every
  /// input is then "").
  /// @throws the exception of the lowest-index task that threw (from another process, an
  ///         smc::Error naming that process and carrying its message), after the tasks in
  ///         flight have finished; nothing after that index is delivered.
  virtual bool map(std::size_t first, std::size_t last, const Task& task, const Input& input,
                   const Deliver& deliver, const std::atomic<bool>* stop = nullptr) const = 0;

  /// Tasks in flight at once over every process: what a caller sizes its batches by.
  virtual std::size_t concurrency() const = 0;
};

/// The threads of this process: each takes the next task as it finishes one, and the
/// calling thread delivers the finished prefix as it grows.
class SMC_API ThreadRunner final : public Runner {
 public:
  /// @param threads at most this many tasks at once (0: default_threads()); with one, the
  ///        tasks run in order on the calling thread.
  explicit ThreadRunner(std::size_t threads = 0);

  bool map(std::size_t first, std::size_t last, const Task& task, const Input& input,
           const Deliver& deliver, const std::atomic<bool>* stop = nullptr) const override;
  std::size_t concurrency() const override { return threads_; }

 private:
  std::size_t threads_;
};

}  // namespace smc
