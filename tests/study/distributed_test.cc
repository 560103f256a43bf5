// How a study spreads over ranks (smc/study/distributed.h), without MPI: one process is the
// leader and runs the tasks itself; a rank of a two-rank job whose other rank is scripted
// shows the policy: the leader refuses a rank whose plugins or job differ, stops with the
// message of a rank that failed, and keeps its own exception; a follower looks in the
// leader's plugin folders first and leaves quietly (FollowerExit) whenever the run stops.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/cluster.h>
#include <smc/base/error.h>
#include <smc/study/distributed.h>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace smc {
namespace {
namespace distributed_test {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct Job {
  std::vector<fs::path> plugins;
  std::string print;
};

Job prepare(const Cluster& cluster, const std::function<Job()>& make) {
  return study::prepare_on_every_rank<Job>(
      cluster, make, [](const Job& j) { return j.plugins; }, [](const Job& j) { return j.print; });
}

// An exception of the leader's own, which must reach its caller as it is.
class Refused : public Error {
 public:
  using Error::Error;
};

// One rank of a two-rank job; the other rank is a script: what it gives to each agree() and
// each gather() in turn, and (to a follower) what the leader broadcasts.
class ScriptedRank final : public Cluster {
 public:
  explicit ScriptedRank(int rank) : rank_(rank) {}

  int rank() const override { return rank_; }
  int size() const override { return 2; }
  const Runner& runner() const override { return runner_; }
  void serve(const Runner::Task& /*task*/) const override {}
  void agree(const std::string& error) const override {
    log.push_back("agree");
    const std::string other = next(other_errors);
    std::string report;
    for (int r = 0; r < 2; ++r) {
      const std::string& message = r == rank_ ? error : other;
      if (message.empty()) continue;
      if (!report.empty()) report += "\n";
      report +=
          "rank " + std::to_string(r) + " (" + (r == rank_ ? "here" : "scripted") + "): " + message;
    }
    if (report.empty()) return;
    if (leader()) throw Error(report);
    throw FollowerExit("stopped by rank 0");
  }
  std::string broadcast(const std::string& text) const override {
    log.push_back("broadcast");
    return leader() ? text : leader_sends;
  }
  std::vector<std::string> gather(const std::string& text) const override {
    log.push_back("gather");
    const std::string other = next(other_gathers);
    if (!leader()) return {};
    return {text, other};
  }
  void check_same_files(const std::vector<fs::path>& files) const override {
    log.push_back("check_same_files");
    checked = files;
  }

  mutable std::deque<std::string> other_errors;   // The other rank's, one per agree().
  mutable std::deque<std::string> other_gathers;  // The other rank's, one per gather().
  std::string leader_sends;                       // What the leader broadcasts (to a follower).
  mutable std::vector<std::string> log;
  mutable std::vector<fs::path> checked;

 private:
  static std::string next(std::deque<std::string>& script) {
    if (script.empty()) return "";
    std::string out = script.front();
    script.pop_front();
    return out;
  }
  int rank_;
  ThreadRunner runner_{1};
};

// Sets an environment variable for the life of the object, then restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* was = std::getenv(name)) was_ = was;
    if (value != nullptr)
      ::setenv(name, value, 1);
    else
      ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (was_)
      ::setenv(name_, was_->c_str(), 1);
    else
      ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> was_;
};

const Job kJob{{"/p/aircraft.so"}, "configuration text\n1000 1"};

TEST(OneProcess, IsTheLeaderAndRunsTheTasksInIndexOrder) {
  const OneProcess one(3);
  EXPECT_TRUE(one.leader());
  EXPECT_EQ(one.rank(), 0);
  EXPECT_EQ(one.size(), 1);
  EXPECT_EQ(one.runner().concurrency(), 3U);
  std::vector<std::string> results;
  EXPECT_TRUE(one.runner().map(
      0, 6, [](std::size_t i, const std::string& in) { return in + std::to_string(i * i); },
      [](std::size_t) { return std::string("r"); },
      [&](std::size_t, std::string&& r) { results.push_back(std::move(r)); }));
  EXPECT_THAT(results, ElementsAre("r0", "r1", "r4", "r9", "r16", "r25"));
  one.serve([](std::size_t, const std::string&) -> std::string {
    throw Error("the leader serves no one");
  });
}

TEST(OneProcess, MakesTheJobOnceAndItsOwnExceptionReachesTheCaller) {
  const OneProcess one(1);
  int made = 0;
  const Job job = prepare(one, [&] {
    ++made;
    return kJob;
  });
  EXPECT_EQ(made, 1);
  EXPECT_EQ(job.print, kJob.print);
  EXPECT_THROW(prepare(one, []() -> Job { throw Refused("no [montecarlo] section"); }), Refused);
}

TEST(OneProcess, IsRefusedWhenAnMpiLauncherStartedSeveralRanks) {
  const ScopedEnv pmi("PMI_SIZE", nullptr);
  {
    const ScopedEnv ompi("OMPI_COMM_WORLD_SIZE", "3");
    EXPECT_EQ(launcher_ranks(), "3");
    try {
      (void)one_process_cluster(1);
      FAIL() << "three ranks, each running the whole study";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("built without MPI"));
    }
  }
  {
    const ScopedEnv ompi("OMPI_COMM_WORLD_SIZE", "1");
    EXPECT_TRUE(one_process_cluster(1)->leader());
  }
  const ScopedEnv ompi("OMPI_COMM_WORLD_SIZE", nullptr);
  EXPECT_EQ(launcher_ranks(), "");
  EXPECT_EQ(launcher_rank(), "0");
  EXPECT_EQ(one_process_cluster(2)->runner().concurrency(), 2U);
}

TEST(PrepareOnEveryRank, TheLeaderRunsWhenTheOtherRankMadeTheSameJob) {
  ScriptedRank leader(0);
  leader.other_gathers = {"/p/aircraft.so\n", kJob.print};
  int made = 0;
  const Job job = prepare(leader, [&] {
    ++made;
    return kJob;
  });
  EXPECT_EQ(made, 1);
  EXPECT_EQ(job.print, kJob.print);
  EXPECT_THAT(leader.checked, ElementsAre(fs::path("/p/aircraft.so")));
  // The leader prepares first; the files are checked before the others prepare.
  EXPECT_THAT(leader.log, ElementsAre("agree", "check_same_files", "broadcast", "agree", "gather",
                                      "gather", "agree"));
}

TEST(PrepareOnEveryRank, TheLeaderRefusesARankWhoseFingerprintDiffers) {
  ScriptedRank leader(0);
  leader.other_gathers = {"/p/aircraft.so\n", "configuration text\n1000 2"};
  try {
    (void)prepare(leader, [] { return kJob; });
    FAIL() << "a rank with another seed";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("rank 1 prepared another job than rank 0"));
    EXPECT_THAT(e.what(), HasSubstr("the same command line"));
  }
}

TEST(PrepareOnEveryRank, TheLeaderRefusesARankThatLoadedOtherPlugins) {
  ScriptedRank leader(0);
  leader.other_gathers = {"/q/aircraft.so\n", kJob.print};
  try {
    (void)prepare(leader, [] { return kJob; });
    FAIL() << "a rank that loaded another file";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("rank 1 loads the plugins\n/q/aircraft.so\nwhere rank 0 "
                                    "loads\n/p/aircraft.so\n"));
  }
}

TEST(PrepareOnEveryRank, TheLeaderStopsWithTheMessageOfARankThatFailedToPrepare) {
  ScriptedRank leader(0);
  leader.other_errors = {"", "no plant plugin 'aircraft' on SMC_PLUGIN_PATH"};
  try {
    (void)prepare(leader, [] { return kJob; });
    FAIL() << "rank 1 failed";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "rank 1 (scripted): no plant plugin 'aircraft' on SMC_PLUGIN_PATH");
  }
  EXPECT_THAT(leader.log, ElementsAre("agree", "check_same_files", "broadcast", "agree"));
}

TEST(PrepareOnEveryRank, TheLeaderKeepsItsOwnExceptionAndTheOthersDoNotPrepare) {
  ScriptedRank leader(0);
  EXPECT_THROW(prepare(leader, []() -> Job { throw Refused("bad key 'plant.x'"); }), Refused);
  EXPECT_THAT(leader.log, ElementsAre("agree"));
}

TEST(PrepareOnEveryRank, AFollowerLooksInTheLeadersPluginFoldersFirst) {
  const ScopedEnv path("SMC_PLUGIN_PATH", "/mine");
  ScriptedRank follower(1);
  follower.leader_sends = "/opt/smc/plugins/aircraft.so\n/opt/other/linear.so\n";
  std::string seen;
  const Job job = prepare(follower, [&] {
    seen = std::getenv("SMC_PLUGIN_PATH");
    return kJob;
  });
  EXPECT_EQ(seen, "/opt/smc/plugins:/opt/other:/mine");
  EXPECT_EQ(job.print, kJob.print);
  EXPECT_TRUE(follower.checked.empty());  // The leader's files, which it broadcasts.
}

TEST(PrepareOnEveryRank, AFollowerLeavesQuietlyWhenTheRunStops) {
  {
    ScriptedRank follower(1);
    follower.other_errors = {"the leader's bad key"};
    bool made = false;
    EXPECT_THROW(prepare(follower,
                         [&] {
                           made = true;
                           return kJob;
                         }),
                 FollowerExit);
    EXPECT_FALSE(made);  // Only after the leader prepared.
  }
  {
    const ScopedEnv path("SMC_PLUGIN_PATH", nullptr);
    ScriptedRank follower(1);
    EXPECT_THROW(prepare(follower, []() -> Job { throw Refused("its own failure"); }),
                 FollowerExit);
  }
  {
    const ScopedEnv path("SMC_PLUGIN_PATH", nullptr);
    ScriptedRank follower(1);
    follower.other_errors = {"", "", "rank 1 prepared another job than rank 0"};
    EXPECT_THROW(prepare(follower, [] { return kJob; }), FollowerExit);
  }
}

}  // namespace distributed_test
}  // namespace
}  // namespace smc
