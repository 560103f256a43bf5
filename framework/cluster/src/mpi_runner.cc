#include <smc/cluster/mpi_runner.h>

#include <mpi.h>
#include <smc/base/bytes.h>
#include <smc/base/parallel.h>
#include <algorithm>
#include <cstdio>
#include <list>
#include <map>
#include <thread>

#include "messages.h"

namespace smc::cluster {

using namespace detail;

namespace {
constexpr int kChunksInHand = 2;
}  // namespace

// What rank 0 keeps between maps: the others' threads and their chunks in flight.
struct MpiRunner::Leader {
  std::vector<std::size_t> threads;  // By rank; rank 0's own at 0.
  std::vector<int> in_flight;        // Chunks handed out and not answered, by rank.
  std::uint64_t map_id = 0;
  bool released = false;
  // Rank 0 never blocks in a send (a rank blocked sending its results to it would wait
  // forever).
  Outbox outbox;
};

MpiRunner::MpiRunner(const Session& session, std::size_t threads)
    : session_(session), threads_(threads == 0 ? default_threads() : threads) {
  if (session_.leader()) {
    leader_ = std::make_unique<Leader>();
    leader_->threads.assign(static_cast<std::size_t>(session_.size()), threads_);
    leader_->in_flight.assign(static_cast<std::size_t>(session_.size()), 0);
  }
}

MpiRunner::~MpiRunner() {
  try {
    release();
  } catch (...) {
  }
}

std::size_t MpiRunner::concurrency() const {
  if (!leader_) return threads_;
  std::size_t n = 0;
  for (std::size_t t : leader_->threads) n += t;
  return n;
}

bool MpiRunner::map(std::size_t first, std::size_t last, const Task& task, const Input& input,
                    const Deliver& deliver, const std::atomic<bool>* stop) const {
  if (!leader_) throw Error("MpiRunner::map() runs on rank 0; the other ranks call serve()");
  if (leader_->released) throw Error("MpiRunner::map() after release()");
  if (session_.size() == 1)
    return ThreadRunner(threads_).map(first, last, task, input, deliver, stop);
  Leader& L = *leader_;
  const std::uint64_t id = ++L.map_id;
  const auto stopped = [stop] { return stop != nullptr && stop->load(); };
  const auto inputs_of = [&](std::size_t begin, std::size_t count) {
    std::vector<std::string> out(count);
    if (input) {
      for (std::size_t i = 0; i < count; ++i) out[i] = input(begin + i);
    }
    return out;
  };
  // Chunks of `grain` tasks per thread: several per rank, so that the quick take more.
  const std::size_t total = last - first;
  const std::size_t grain = std::clamp<std::size_t>(total / (8 * concurrency()), 1, 16);

  // Rank 0's own share, on a thread of its own: this thread only communicates.
  ChunkThread local(task, threads_, stop);
  int local_in_flight = 0;

  std::map<std::size_t, Done> ready;  // By first index, until delivered.
  std::size_t next = first, delivered = first;
  bool failed = false;
  {
    while (delivered < last) {
      bool busy = false;
      if (!stopped() && !failed) {
        for (std::size_t r = 1; r < L.threads.size(); ++r) {
          while (L.in_flight[r] < kChunksInHand && next < last) {
            const std::size_t n = std::min(grain * L.threads[r], last - next);
            ByteWriter w;
            w.put_size(id);
            w.put_size(next);
            w.put_strings(inputs_of(next, n));
            L.outbox.post(w.take(), static_cast<int>(r), kAssign);
            ++L.in_flight[r];
            next += n;
            busy = true;
          }
        }
        while (local_in_flight < kChunksInHand && next < last) {
          const std::size_t n = std::min(grain * threads_, last - next);
          local.push({id, next, inputs_of(next, n)});
          ++local_in_flight;
          next += n;
          busy = true;
        }
      }
      L.outbox.reap();
      int source = 0, tag = 0;
      while (const std::optional<std::string> bytes = try_receive(MPI_ANY_SOURCE, source, tag)) {
        busy = true;
        ByteReader in(*bytes);
        const auto r = static_cast<std::size_t>(source);
        if (tag == kReady) {
          L.threads[r] = static_cast<std::size_t>(in.get_size());
          continue;
        }
        --L.in_flight[r];
        if (in.get_size() != id) continue;  // A chunk of a map that stopped: dropped.
        Done d;
        d.first = static_cast<std::size_t>(in.get_size());
        d.results = in.get_strings();
        if (in.get_bool()) {
          const std::uint64_t kind = in.get_size();
          const std::string what = in.get_string();
          d.error = remote_error(
              kind, "rank " + std::to_string(r) + " (" + in.get_string() + "): " + what);
          failed = true;
        }
        ready.emplace(d.first, std::move(d));
      }
      // This thread waits only when nothing happened: for rank 0's own results, or a while.
      const bool idle = !busy && !(stopped() && local_in_flight == 0);
      for (auto& [chunk, d] : local.take(idle ? kLeaderPoll : std::chrono::microseconds(0))) {
        failed = failed || d.error != nullptr;
        --local_in_flight;
        ready.emplace(d.first, std::move(d));
      }
      // Deliver in order; a chunk cut short by an error or a stop ends the map there.
      for (auto it = ready.begin(); it != ready.end() && it->first == delivered;) {
        Done& d = it->second;
        for (std::string& result : d.results) deliver(delivered++, std::move(result));
        if (d.error) std::rethrow_exception(d.error);
        if (d.skipped) break;
        it = ready.erase(it);
      }
      if (stopped() && local_in_flight == 0) {
        return delivered == last;
      }
    }
  }
  return true;
}

void MpiRunner::release() const {
  if (!leader_ || leader_->released) return;
  Leader& L = *leader_;
  L.released = true;
  if (session_.size() == 1) return;
  for (int r = 1; r < session_.size(); ++r) {
    ByteWriter w;
    w.put_size(0);
    w.put_size(0);
    w.put_strings({});
    L.outbox.post(w.take(), r, kAssign);
  }
  // The chunks in flight (after a stop or an error) are received and dropped, so that no
  // rank stays blocked sending them.
  auto said = std::chrono::steady_clock::now();
  for (;;) {
    int waiting = 0;
    for (int n : L.in_flight) waiting += n;
    const bool sent = L.outbox.reap();
    if (waiting == 0 && sent) return;
    int source = 0, tag = 0;
    if (try_receive(MPI_ANY_SOURCE, source, tag)) {
      if (tag == kResult) --L.in_flight[static_cast<std::size_t>(source)];
      continue;
    }
    if (std::chrono::steady_clock::now() - said > std::chrono::seconds(30)) {
      said = std::chrono::steady_clock::now();
      std::fprintf(stderr, "smc: waiting for %d chunk(s) in flight on the other ranks\n", waiting);
    }
    std::this_thread::sleep_for(kPoll);
  }
}

}  // namespace smc::cluster
