#pragma once
/// @file mpi_runner.h
/// A Runner over the ranks of an MPI job. Rank 0 (the leader) hands out chunks of tasks as
/// ranks ask for them (each rank keeps two in hand, so that it never waits), evaluates a
/// share itself on a thread of its own, and delivers every result in index order: the answer
/// is the same whatever the ranks, the threads, or which rank was quickest. The other ranks
/// call serve() with the same task and evaluate what they are given until release().

#include <smc/base/runner.h>
#include <smc/cluster/session.h>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace smc::cluster {

class MpiRunner final : public Runner {
 public:
  /// @param threads tasks at once on this rank (0: default_threads()).
  MpiRunner(const Session& session, std::size_t threads);
  /// On rank 0, release() if not done yet.
  ~MpiRunner() override;
  MpiRunner(const MpiRunner&) = delete;
  MpiRunner& operator=(const MpiRunner&) = delete;

  /// Rank 0 only. As Runner::map(); a stop returns without waiting for other ranks' chunks
  /// in flight (their results are dropped).
  /// @throws Error on another rank than 0, and for a task that threw on another rank (naming
  ///         the rank, its host and the task's message).
  bool map(std::size_t first, std::size_t last, const Task& task, const Input& input,
           const Deliver& deliver, const std::atomic<bool>* stop = nullptr) const override;
  std::size_t concurrency() const override;

  /// Ranks other than 0: evaluates the chunks rank 0 hands out, `threads` at a time, until
  /// rank 0 calls release(). For tests only, SMC_TEST_RANK_EXIT="R:K" makes rank R end at
  /// once (std::_Exit(1), without MPI_Finalize) when it has evaluated K tasks: a node lost
  /// mid-run. An error outside the tasks (a corrupt message) ends the job (MPI_Abort) with
  /// this rank's message rather than leave rank 0 waiting.
  void serve(const Task& task) const;

  /// Rank 0: lets every other rank leave serve(), after their chunks in flight (which are
  /// received and dropped; a note every 30 s says how many are still awaited).
  void release() const;

 private:
  struct Leader;
  void serve_chunks(const Task& task) const;
  const Session& session_;
  std::size_t threads_;
  std::unique_ptr<Leader> leader_;
};

}  // namespace smc::cluster
