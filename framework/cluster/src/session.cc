#include <smc/cluster/session.h>

#include <mpi.h>
#include <cstdlib>

namespace smc::cluster {

bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

Session::Session() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  char name[MPI_MAX_PROCESSOR_NAME] = {};
  int length = 0;
  MPI_Get_processor_name(name, &length);
  host_.assign(name, static_cast<std::size_t>(length));
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw Error(
        "this MPI offers no threads beside the one that calls it (MPI_THREAD_FUNNELED); "
        "use an MPI built with thread support, such as Debian's OpenMPI");
  }
}

Session::~Session() {
  MPI_Finalize();
}

std::string Session::broadcast(const std::string& text) const {
  unsigned long long n = text.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  std::string out = leader() ? text : std::string(n, '\0');
  MPI_Bcast(out.data(), static_cast<int>(n), MPI_BYTE, 0, MPI_COMM_WORLD);
  return out;
}

std::vector<std::string> Session::gather(const std::string& text) const {
  const int n = static_cast<int>(text.size());
  std::vector<int> sizes(leader() ? static_cast<std::size_t>(size_) : 0);
  MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(sizes.size());
  int total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = total;
    total += sizes[r];
  }
  std::string all(static_cast<std::size_t>(total), '\0');
  MPI_Gatherv(text.data(), n, MPI_BYTE, all.data(), sizes.data(), offsets.data(), MPI_BYTE, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> out;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    out.push_back(
        all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r])));
  }
  return out;
}

void Session::agree(const std::string& error) const {
  const std::vector<std::string> all = gather(host_ + "\n" + error);
  std::string report;
  for (std::size_t r = 0; r < all.size(); ++r) {
    const std::size_t cut = all[r].find('\n');
    const std::string message = all[r].substr(cut + 1);
    if (message.empty()) continue;
    if (!report.empty()) report += "\n";
    report += "rank " + std::to_string(r) + " (" + all[r].substr(0, cut) + "): " + message;
  }
  const std::string verdict = broadcast(report);
  if (verdict.empty()) return;
  if (leader()) throw Error(verdict);
  throw FollowerExit("stopped by rank 0");
}

void Session::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

}  // namespace smc::cluster
