#include <smc/base/cluster.h>

#include <cstdlib>

namespace smc {

void OneProcess::serve(const Runner::Task& /*task*/) const {}

void OneProcess::agree(const std::string& error) const {
  if (!error.empty()) throw Error(error);
}

void OneProcess::check_same_files(const std::vector<std::filesystem::path>& /*files*/) const {}

std::string launcher_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* v = std::getenv(name)) return v;
  }
  return "";
}

std::string launcher_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK"}) {
    if (const char* v = std::getenv(name)) return v;
  }
  return "0";
}

std::unique_ptr<Cluster> one_process_cluster(std::size_t threads) {
  const std::string size = launcher_ranks();
  if (!size.empty() && size != "1") {
    throw Error(
        "this smc was built without MPI, so its ranks would each run the whole study: "
        "install libopenmpi-dev, rebuild (scripts/build.sh), or run without mpirun");
  }
  return std::make_unique<OneProcess>(threads);
}

}  // namespace smc
