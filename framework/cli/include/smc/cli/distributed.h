#pragma once
/// @file distributed.h
/// How a study command (tune, compare, montecarlo) runs: in one process, or as one rank of
/// an MPI job when mpirun or srun started it (and smc was built with MPI). Every rank
/// prepares the same job; rank 0 prepares first, checks that the plugins it resolved are the
/// same file on every rank, runs the study over a Runner and writes; the others serve tasks.

#include <smc/base/error.h>
#include <smc/base/parallel.h>
#include <smc/base/runner.h>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#ifdef SMC_HAVE_MPI
#include <smc/cluster/mpi_runner.h>
#include <smc/cluster/same_files.h>
#include <smc/cluster/session.h>
#endif

namespace smc::cli {

/// Thrown on ranks other than 0 when rank 0 reports the error: the rank leaves quietly with
/// 0 (rank 0 exits non-zero, so the job fails; a rank that exited non-zero first would make
/// mpirun end rank 0 before it prints).
class QuietExit : public Error {
 public:
  using Error::Error;
};

/// The ranks and this process's rank as an MPI launcher announces them in the environment
/// (OpenMPI's mpirun, Slurm's srun with PMI); empty when not launched so.
inline std::string launcher_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* v = std::getenv(name)) return v;
  }
  return "";
}
inline std::string launcher_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK"}) {
    if (const char* v = std::getenv(name)) return v;
  }
  return "0";
}

class Distributed {
 public:
  /// Starts MPI when an MPI launcher started this process.
  /// @throws Error when launched by MPI with more than one rank but built without MPI.
  explicit Distributed(std::size_t threads) {
#ifdef SMC_HAVE_MPI
    if (cluster::launched_by_mpi()) {
      session_ = std::make_unique<cluster::Session>();
      mpi_ = std::make_unique<cluster::MpiRunner>(*session_, threads);
      if (threads > default_threads()) {
        // A launcher that binds each rank to a core puts all its threads on that core.
        std::cerr << ("smc: warning: rank " + std::to_string(session_->rank()) + " may run on " +
                      std::to_string(default_threads()) + " CPU(s) but flies " +
                      std::to_string(threads) +
                      " tasks at once: start it with `mpirun --bind-to none` or `--map-by "
                      "slot:PE=" +
                      std::to_string(threads) +
                      "` (Slurm: --cpus-per-task=" + std::to_string(threads) + ")\n");
      }
      return;
    }
#else
    const std::string size = launcher_ranks();
    if (!size.empty() && size != "1") {
      throw Error(
          "this smc was built without MPI, so its ranks would each run the whole study: "
          "install libopenmpi-dev, rebuild (scripts/build.sh), or run without mpirun");
    }
#endif
    threads_ = std::make_unique<ThreadRunner>(threads);
  }
  ~Distributed() {
#ifdef SMC_HAVE_MPI
    mpi_.reset();  // Releases the other ranks before MPI_Finalize.
#endif
  }

  bool leader() const {
#ifdef SMC_HAVE_MPI
    if (session_) return session_->leader();
#endif
    return true;
  }
  int ranks() const {
#ifdef SMC_HAVE_MPI
    if (session_) return session_->size();
#endif
    return 1;
  }
  const Runner& runner() const {
#ifdef SMC_HAVE_MPI
    if (mpi_) return *mpi_;
#endif
    return *threads_;
  }

  /// Prepares the job on every rank: rank 0 first, then, once the `plugins` it resolved are
  /// the same files everywhere, the others. An error on any rank stops every rank: rank 0
  /// throws (its own exception, or one naming the ranks that failed), the others QuietExit.
  /// `fingerprint` is what must be the same on every rank for the job to be the same (the
  /// configuration's text and the options that change the result).
  template <class Job>
  Job prepare(const std::function<Job()>& make,
              const std::function<std::vector<std::filesystem::path>(const Job&)>& plugins,
              const std::function<std::string(const Job&)>& fingerprint) {
#ifdef SMC_HAVE_MPI
    if (session_) {
      std::optional<Job> job;
      if (leader())
        agree(attempt([&] { job.emplace(make()); }));
      else
        agree(nullptr);
      const std::vector<std::filesystem::path> files =
          job ? plugins(*job) : std::vector<std::filesystem::path>{};
      guard([&] { cluster::check_same_files(*session_, files); });
      // The others look in rank 0's plugin folders first, so that a plant named by its name
      // resolves to the file rank 0 loaded; then every rank's files are compared with its.
      const std::string leader_files = session_->broadcast(lines(files));
      if (!leader()) {
        std::string folders;
        for (std::size_t at = 0; at < leader_files.size();) {
          const std::size_t end = leader_files.find('\n', at);
          folders +=
              std::filesystem::path(leader_files.substr(at, end - at)).parent_path().string() + ":";
          at = end + 1;
        }
        const char* given = std::getenv("SMC_PLUGIN_PATH");
        ::setenv("SMC_PLUGIN_PATH", (folders + (given != nullptr ? given : "")).c_str(), 1);
        agree(attempt([&] { job.emplace(make()); }));
      } else {
        agree(nullptr);
      }
      const std::vector<std::string> loaded = session_->gather(lines(plugins(*job)));
      const std::vector<std::string> prints = session_->gather(fingerprint(*job));
      std::string differ;
      for (std::size_t r = 1; r < loaded.size() && differ.empty(); ++r) {
        if (loaded[r] != leader_files) {
          differ = "rank " + std::to_string(r) + " loads the plugins\n" + loaded[r] +
                   "where rank 0 loads\n" + leader_files +
                   "give the plant by the same path on every rank (plant.plugin)";
        } else if (prints[r] != prints[0]) {
          differ = "rank " + std::to_string(r) +
                   " prepared another job than rank 0 (its configuration text, samples or "
                   "seed differ): start every rank with the same command line and the same "
                   "configuration files";
        }
      }
      guard([&] { session_->agree(differ); });
      return std::move(*job);
    }
#else
    (void)plugins;
    (void)fingerprint;
#endif
    return make();
  }

  /// Ranks other than 0: evaluates rank 0's tasks until it releases them.
  void serve(const Runner::Task& task) const {
#ifdef SMC_HAVE_MPI
    mpi_->serve(task);
#else
    (void)task;
#endif
  }

 private:
#ifdef SMC_HAVE_MPI
  static std::string lines(const std::vector<std::filesystem::path>& files) {
    std::string out;
    for (const std::filesystem::path& f : files) out += f.string() + "\n";
    return out;
  }
  static std::exception_ptr attempt(const std::function<void()>& step) {
    try {
      step();
    } catch (...) {
      return std::current_exception();
    }
    return nullptr;
  }
  // Collective: every rank learns whether any failed; rank 0 rethrows its own exception when
  // it had one, the others leave quietly.
  void agree(std::exception_ptr mine) {
    std::string text;
    if (mine) {
      try {
        std::rethrow_exception(mine);
      } catch (const std::exception& e) {
        text = e.what();
      } catch (...) {
      }
      if (text.empty()) text = "an error without a message";
    }
    guard([&] { session_->agree(text); }, mine);
  }
  // Runs a collective step: a failure reported by rank 0 ends the other ranks quietly.
  void guard(const std::function<void()>& step, std::exception_ptr own = nullptr) {
    try {
      step();
    } catch (const cluster::FollowerExit& e) {
      throw QuietExit(e.what());
    } catch (const Error&) {
      if (own) std::rethrow_exception(own);
      throw;
    }
  }
  std::unique_ptr<cluster::Session> session_;
  std::unique_ptr<cluster::MpiRunner> mpi_;
#endif
  std::unique_ptr<ThreadRunner> threads_;
};

}  // namespace smc::cli
