#pragma once
/// @file cluster.h
/// The processes one study runs on, beside the Runner its tasks run over: one process
/// (OneProcess, always the leader), or the ranks of an MPI job (smc/cluster/mpi_cluster.h).
/// The leader (rank 0) maps the study's tasks over runner(); the other ranks serve() them.
/// The collective steps here (agree, broadcast, gather, check_same_files) are what a front
/// end needs to prepare the same job on every rank before any work:
/// study::prepare_on_every_rank() (smc/study/distributed.h) is that policy.

#include <smc/base/error.h>
#include <smc/base/export.h>
#include <smc/base/runner.h>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace smc {

/// Thrown on a rank other than the leader when the job stops for an error that the leader
/// reports: the rank leaves quietly, and with 0 (the leader prints the message once and
/// exits non-zero, so the job fails; a rank that exited non-zero first would make mpirun end
/// the leader before it prints).
class FollowerExit : public Error {
 public:
  using Error::Error;
};

/// The processes (ranks) of one study. Every collective step must be called by every rank,
/// in the same order, from the thread that made the cluster.
class SMC_API Cluster {
 public:
  virtual ~Cluster() = default;

  /// This process's rank, 0 (the leader) to size() - 1.
  virtual int rank() const = 0;
  /// How many ranks the study runs on.
  virtual int size() const = 0;
  /// True on rank 0, which maps the tasks over runner(), and alone writes.
  bool leader() const { return rank() == 0; }

  /// The leader only: where the study's tasks run (every rank's threads).
  virtual const Runner& runner() const = 0;
  /// Ranks other than the leader: evaluates the leader's tasks until the leader releases
  /// them (when the cluster is destroyed there). `task` must be the leader's, prepared alike.
  virtual void serve(const Runner::Task& task) const = 0;

  /// Collective: every rank gives its own error ("" when it has none). Returns when every
  /// rank gave "".
  /// @throws Error on the leader naming each rank that failed (and its message);
  ///         FollowerExit on the others.
  virtual void agree(const std::string& error) const = 0;
  /// Collective: the leader's `text` on every rank.
  virtual std::string broadcast(const std::string& text) const = 0;
  /// Collective: every rank's `text`, gathered on the leader in rank order (empty elsewhere).
  virtual std::vector<std::string> gather(const std::string& text) const = 0;
  /// Collective: the leader's `files` (by absolute path) are present, and the same bytes,
  /// on every rank.
  /// @throws Error on the leader naming every rank where a file is missing or differs;
  ///         FollowerExit on the others.
  virtual void check_same_files(const std::vector<std::filesystem::path>& files) const = 0;
};

/// One process: the leader, alone; its tasks run on a ThreadRunner. Its collective steps
/// are trivial (broadcast and gather hand back `text`, agree throws Error(error) for an
/// error, the files are this process's own).
class SMC_API OneProcess final : public Cluster {
 public:
  /// @param threads tasks at once (0: default_threads()).
  explicit OneProcess(std::size_t threads = 0) : runner_(threads) {}

  int rank() const override { return 0; }
  int size() const override { return 1; }
  const Runner& runner() const override { return runner_; }
  /// Returns at once: the leader serves no one.
  void serve(const Runner::Task& task) const override;
  void agree(const std::string& error) const override;
  std::string broadcast(const std::string& text) const override { return text; }
  std::vector<std::string> gather(const std::string& text) const override { return {text}; }
  void check_same_files(const std::vector<std::filesystem::path>& files) const override;

 private:
  ThreadRunner runner_;
};

/// The ranks and this process's rank as an MPI launcher announces them in the environment
/// (OpenMPI's mpirun: OMPI_COMM_WORLD_SIZE and _RANK; Slurm's srun with PMI: PMI_SIZE and
/// PMI_RANK). launcher_ranks() is "" when not launched so, launcher_rank() "0".
SMC_API std::string launcher_ranks();
SMC_API std::string launcher_rank();

/// The cluster of a front end built without MPI: one process.
/// @param threads tasks at once (0: default_threads()).
/// @throws Error when an MPI launcher started this process as one of several ranks (each
///         would run the whole study).
SMC_API std::unique_ptr<Cluster> one_process_cluster(std::size_t threads);

}  // namespace smc
