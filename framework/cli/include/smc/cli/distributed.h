#pragma once
/// @file distributed.h
/// The cluster a study command (tune, compare, montecarlo) runs on: the ranks of an MPI job
/// when mpirun or srun started it and smc was built with MPI (smc/cluster/mpi_cluster.h),
/// otherwise one process. The policy (prepare on every rank, serve, map) is the study's:
/// smc/study/distributed.h.

#include <smc/base/cluster.h>
#include <smc/study/distributed.h>
#include <cstddef>
#include <memory>

#ifdef SMC_HAVE_MPI
#include <smc/cluster/mpi_cluster.h>
#endif

namespace smc::cli {

/// The cluster of this process, on `threads` threads a rank.
/// @throws Error when launched by MPI with more than one rank but built without MPI.
inline std::unique_ptr<Cluster> join_cluster(std::size_t threads) {
#ifdef SMC_HAVE_MPI
  return cluster::join(threads);
#else
  return one_process_cluster(threads);
#endif
}

}  // namespace smc::cli
