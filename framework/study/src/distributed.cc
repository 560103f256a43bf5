#include <smc/study/distributed.h>

#include <cstdlib>
#include <exception>

namespace smc::study::detail {

// A named namespace of its own: the study floor compiles as one unit (smc_unity).
namespace every_rank {

std::string lines(const std::vector<std::filesystem::path>& files) {
  std::string out;
  for (const std::filesystem::path& f : files) out += f.string() + "\n";
  return out;
}

std::exception_ptr attempt(const std::function<void()>& step) {
  try {
    step();
  } catch (...) {
    return std::current_exception();
  }
  return nullptr;
}

// Runs a collective step: a stop that the leader reports ends the other ranks quietly
// (FollowerExit); on the leader, its own exception when it had one.
void guard(const std::function<void()>& step, std::exception_ptr own = nullptr) {
  try {
    step();
  } catch (const FollowerExit&) {
    throw;
  } catch (const Error&) {
    if (own) std::rethrow_exception(own);
    throw;
  }
}

// Collective: every rank learns whether any failed; the leader rethrows its own exception
// when it had one, the others leave quietly.
void agree(const Cluster& cluster, std::exception_ptr mine) {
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
  guard([&] { cluster.agree(text); }, mine);
}

}  // namespace every_rank

void prepare_on_every_rank(const Cluster& cluster, const std::function<void()>& make,
                           const std::function<std::vector<std::filesystem::path>()>& plugins,
                           const std::function<std::string()>& fingerprint) {
  const bool leader = cluster.leader();
  if (leader)
    every_rank::agree(cluster, every_rank::attempt(make));
  else
    every_rank::agree(cluster, nullptr);
  const std::vector<std::filesystem::path> files = plugins();
  every_rank::guard([&] { cluster.check_same_files(files); });
  // The others look in the leader's plugin folders first, so that a plant named by its name
  // resolves to the file the leader loaded; then every rank's files are compared with its.
  const std::string leader_files = cluster.broadcast(every_rank::lines(files));
  if (!leader) {
    std::string folders;
    for (std::size_t at = 0; at < leader_files.size();) {
      const std::size_t end = leader_files.find('\n', at);
      folders +=
          std::filesystem::path(leader_files.substr(at, end - at)).parent_path().string() + ":";
      at = end + 1;
    }
    const char* given = std::getenv("SMC_PLUGIN_PATH");
    ::setenv("SMC_PLUGIN_PATH", (folders + (given != nullptr ? given : "")).c_str(), 1);
    every_rank::agree(cluster, every_rank::attempt(make));
  } else {
    every_rank::agree(cluster, nullptr);
  }
  const std::vector<std::string> loaded = cluster.gather(every_rank::lines(plugins()));
  const std::vector<std::string> prints = cluster.gather(fingerprint());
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
  every_rank::guard([&] { cluster.agree(differ); });
}

}  // namespace smc::study::detail
