// An MPI program for mpi_runner_test.cc: MpiRunner on tasks of uneven cost, checked on rank 0.
//   runner_probe order THREADS   1000 tasks: every result in index order, from several ranks
//   runner_probe throw THREADS   task 37 throws: the map throws its message, 37 delivered
//   runner_probe stop THREADS    stopped after 100 deliveries, then a second map completes
// Prints one line on rank 0 ("ok ..." or "FAIL ...") and exits 0 when it holds.

#include <smc/base/error.h>
#include <smc/cluster/mpi_runner.h>
#include <smc/cluster/session.h>
#include <chrono>
#include <cstdio>
#include <set>
#include <string>
#include <thread>

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const std::string mode = argv[1];
  smc::cluster::Session session;
  const smc::cluster::MpiRunner runner(session, std::stoul(argv[2]));
  const std::string rank = std::to_string(session.rank());
  const smc::Runner::Task task = [&](std::size_t i, const std::string& input) {
    // Uneven: some tasks take 40 times others.
    std::this_thread::sleep_for(std::chrono::microseconds(50 + (i * 7919 % 41) * 50));
    if (mode == "throw" && i == 37) throw smc::Error("task 37 refuses");
    return input + "=" + std::to_string(i * i) + "@" + rank;
  };
  if (!session.leader()) {
    runner.serve(task);
    return 0;
  }
  const auto input = [](std::size_t i) { return "in" + std::to_string(i); };
  std::size_t expected = 0;
  std::set<std::string> ranks;
  std::string fail;
  std::atomic<bool> stop{false};
  const auto deliver = [&](std::size_t i, std::string&& r) {
    const std::string want = "in" + std::to_string(i) + "=" + std::to_string(i * i) + "@";
    if (i != expected || r.compare(0, want.size(), want) != 0) {
      if (fail.empty()) fail = "result " + std::to_string(i) + " '" + r + "' out of order";
    }
    ranks.insert(r.substr(want.size()));
    ++expected;
    if (mode == "stop" && expected == 100) stop = true;
  };
  bool complete = false;
  std::string thrown;
  try {
    complete = runner.map(0, 1000, task, input, deliver, &stop);
  } catch (const smc::Error& e) {
    thrown = e.what();
  }
  if (mode == "order" && (!complete || expected != 1000)) fail = "incomplete";
  if (mode == "order" && ranks.size() != static_cast<std::size_t>(session.size())) {
    fail = "only " + std::to_string(ranks.size()) + " ranks took tasks";
  }
  if (mode == "throw" && (thrown.find("task 37 refuses") == std::string::npos || expected != 37)) {
    fail = "threw '" + thrown + "' after " + std::to_string(expected) + " results";
  }
  if (mode == "stop") {
    if (complete || expected < 100 || expected >= 1000) fail = "the stop did not stop";
    // The runner serves the next map, the dropped chunks of this one notwithstanding.
    expected = 2000;
    if (!runner.map(2000, 2300, task, input, deliver) || expected != 2300) fail = "no second map";
  }
  runner.release();
  std::printf("%s %s: %zu results from %zu ranks%s%s\n", fail.empty() ? "ok" : "FAIL", mode.c_str(),
              expected, ranks.size(), thrown.empty() ? "" : "; threw: ", thrown.c_str());
  std::printf("%s\n", fail.c_str());
  return fail.empty() ? 0 : 1;
}
