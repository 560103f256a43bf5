#include <smc/cluster/mpi_runner.h>

#include <mpi.h>
#include <smc/base/bytes.h>
#include <smc/base/parallel.h>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <thread>

#include "messages.h"

namespace smc::cluster {

using namespace detail;

void MpiRunner::serve(const Task& task) const {
  if (leader_) throw Error("MpiRunner::serve() runs on ranks other than 0");
  // Anything that escapes would leave rank 0 waiting for this rank's chunks: end the job.
  try {
    serve_chunks(task);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "smc: error: rank %d (%s): %s\n", session_.rank(), session_.host().c_str(),
                 e.what());
    session_.abort(1);
  }
}

namespace {

std::string encode_results(std::uint64_t id, std::uint64_t first, const Done& d,
                           const std::string& host) {
  ByteWriter w;
  w.put_size(id);
  w.put_size(first);
  w.put_strings(d.results);
  w.put_bool(d.error != nullptr);
  if (d.error) {
    w.put_size(kind_of(d.error));
    w.put_string(message_of(d.error));
    w.put_string(host);
  }
  return w.take();
}

}  // namespace

void MpiRunner::serve_chunks(const Task& task) const {
  std::optional<long long> exit_after;
  if (const char* spec = std::getenv("SMC_TEST_RANK_EXIT")) {
    const std::string s = spec;
    const std::size_t colon = s.find(':');
    if (colon != std::string::npos && std::stoi(s.substr(0, colon)) == session_.rank()) {
      exit_after = std::stoll(s.substr(colon + 1));
    }
  }
  {
    ByteWriter w;
    w.put_size(threads_);
    send(w.bytes(), 0, kReady);
  }
  // The tasks run on a thread of their own, and the results go out with MPI_Isend: the tasks
  // never wait for rank 0 to take a message (above the eager limit, a send waits for the
  // receiver, and OpenMPI spins while it waits). This thread only communicates, as rank 0's
  // main thread does, waking for a finished chunk or every kLeaderPoll.
  Outbox outbox;
  ChunkThread tasks(task, threads_, nullptr);
  {
    long long evaluated = 0;
    std::size_t in_hand = 0;  // Assigned and not yet answered.
    bool release_seen = false;
    while (!release_seen || in_hand > 0) {
      int source = 0, tag = 0;
      while (std::optional<std::string> bytes = try_receive(0, source, tag)) {
        ByteReader in(*bytes);
        ChunkThread::Chunk a;
        a.id = in.get_size();
        a.first = static_cast<std::size_t>(in.get_size());
        a.inputs = in.get_strings();
        if (a.inputs.empty()) {
          release_seen = true;  // The chunks in hand are still answered (rank 0 drains them).
          continue;
        }
        ++in_hand;
        tasks.push(std::move(a));
      }
      outbox.reap();
      for (auto& [a, d] : tasks.take(kLeaderPoll)) {
        evaluated += static_cast<long long>(d.results.size());
        if (exit_after && evaluated >= *exit_after) std::_Exit(1);
        std::string message = encode_results(a.id, a.first, d, session_.host());
        if (message.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
          d.results.clear();
          d.error = std::make_exception_ptr(
              Error("the results of tasks " + std::to_string(a.first) + " to " +
                    std::to_string(a.first + a.inputs.size() - 1) + " take " +
                    std::to_string(message.size()) +
                    " bytes, more than one MPI message holds (2 GiB): fly fewer tasks at once per "
                    "rank (--threads), or keep no trajectories"));
          message = encode_results(a.id, a.first, d, session_.host());
        }
        outbox.post(std::move(message), 0, kResult);
        --in_hand;
      }
    }
    while (!outbox.reap()) std::this_thread::sleep_for(kPoll);  // Before MPI_Finalize.
  }
}

}  // namespace smc::cluster
