#pragma once
/// @file mpi_cluster.h
/// The ranks of an MPI job as a Cluster (smc/base/cluster.h): a Session for the collective
/// steps and an MpiRunner for the tasks. A front end built with MPI calls join(); one
/// without, smc::one_process_cluster().

#include <smc/base/cluster.h>
#include <smc/cluster/mpi_runner.h>
#include <smc/cluster/session.h>
#include <cstddef>
#include <memory>

namespace smc::cluster {

class MpiCluster final : public Cluster {
 public:
  /// Starts MPI (at most one per process) and the runner over its ranks. Warns on stderr
  /// when `threads` is more than the CPUs this rank may run on (a launcher that binds each
  /// rank to a core puts all its threads on that core).
  /// @param threads tasks at once on this rank (0: default_threads()).
  /// @throws Error when MPI offers less than funneled threads.
  explicit MpiCluster(std::size_t threads);
  /// Releases the other ranks (on rank 0), then MPI_Finalize.
  ~MpiCluster() override;
  MpiCluster(const MpiCluster&) = delete;
  MpiCluster& operator=(const MpiCluster&) = delete;

  int rank() const override { return session_->rank(); }
  int size() const override { return session_->size(); }
  const Runner& runner() const override { return *runner_; }
  void serve(const Runner::Task& task) const override { runner_->serve(task); }
  void agree(const std::string& error) const override { session_->agree(error); }
  std::string broadcast(const std::string& text) const override {
    return session_->broadcast(text);
  }
  std::vector<std::string> gather(const std::string& text) const override {
    return session_->gather(text);
  }
  void check_same_files(const std::vector<std::filesystem::path>& files) const override;

  const Session& session() const { return *session_; }

 private:
  std::unique_ptr<Session> session_;
  std::unique_ptr<MpiRunner> runner_;
};

/// The cluster this process belongs to: an MpiCluster when an MPI launcher started it
/// (launched_by_mpi()), otherwise one process (OneProcess) on `threads` threads.
/// @throws as MpiCluster's constructor.
std::unique_ptr<smc::Cluster> join(std::size_t threads);

}  // namespace smc::cluster
