#pragma once
/// @file session.h
/// The MPI job this process belongs to: MPI_Init_thread and MPI_Finalize, the rank, and the
/// two collective steps every distributed study takes before any work (agree on errors,
/// broadcast from the leader). Only the thread that made the Session calls MPI.

#include <smc/base/cluster.h>
#include <smc/base/error.h>
#include <string>
#include <vector>

namespace smc::cluster {

/// True when an MPI launcher started this process: OpenMPI's mpirun or mpiexec
/// (OMPI_COMM_WORLD_SIZE), or Slurm's srun with PMI or PMIx (PMI_SIZE, PMIX_RANK).
bool launched_by_mpi();

/// Thrown on a rank other than 0 when the job stops for an error that rank 0 reports: the
/// rank leaves quietly (rank 0 prints the message once). The one of smc/base/cluster.h.
using FollowerExit = smc::FollowerExit;

/// MPI for the life of the object (at most one per process).
class Session {
 public:
  /// Initializes MPI with MPI_THREAD_FUNNELED: a rank's tasks run on threads of its own, and
  /// only the thread that made the Session communicates.
  /// @throws Error when MPI offers less than funneled threads.
  Session();
  ~Session();  ///< MPI_Finalize.
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool leader() const { return rank_ == 0; }
  /// The host this rank runs on (MPI_Get_processor_name).
  const std::string& host() const { return host_; }

  /// Collective: every rank gives its own error ("" when it has none). Returns when every
  /// rank gave "".
  /// @throws Error on rank 0 naming each rank that failed, with its host and message;
  ///         FollowerExit on the others.
  void agree(const std::string& error) const;

  /// Collective: rank 0's `text` on every rank.
  std::string broadcast(const std::string& text) const;

  /// Collective: every rank's `text`, gathered on rank 0 in rank order (empty elsewhere).
  std::vector<std::string> gather(const std::string& text) const;

  /// Ends every rank of the job at once with `code` (MPI_Abort).
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  std::string host_;
};

}  // namespace smc::cluster
