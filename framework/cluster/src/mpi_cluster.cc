#include <smc/cluster/mpi_cluster.h>

#include <smc/base/parallel.h>
#include <smc/cluster/same_files.h>
#include <iostream>
#include <string>

namespace smc::cluster {

MpiCluster::MpiCluster(std::size_t threads)
    : session_(std::make_unique<Session>()),
      runner_(std::make_unique<MpiRunner>(*session_, threads)) {
  if (threads > default_threads()) {
    // A launcher that binds each rank to a core puts all its threads on that core.
    std::cerr << ("smc: warning: rank " + std::to_string(session_->rank()) + " may run on " +
                  std::to_string(default_threads()) + " CPU(s) but flies " +
                  std::to_string(threads) +
                  " tasks at once: start it with `mpirun --bind-to none` or `--map-by "
                  "slot:PE=" +
                  std::to_string(threads) + "` (Slurm: --cpus-per-task=" + std::to_string(threads) +
                  ")\n");
  }
}

MpiCluster::~MpiCluster() {
  runner_.reset();  // Releases the other ranks before MPI_Finalize.
}

void MpiCluster::check_same_files(const std::vector<std::filesystem::path>& files) const {
  cluster::check_same_files(*session_, files);
}

std::unique_ptr<smc::Cluster> join(std::size_t threads) {
  if (launched_by_mpi()) return std::make_unique<MpiCluster>(threads);
  return std::make_unique<OneProcess>(threads);
}

}  // namespace smc::cluster
