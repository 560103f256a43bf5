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
  long long evaluated = 0;
  for (;;) {
    int source = 0, tag = 0;
    std::optional<std::string> bytes;
    while (!(bytes = try_receive(0, source, tag))) std::this_thread::sleep_for(kPoll);
    ByteReader in(*bytes);
    const std::uint64_t id = in.get_size();
    const std::uint64_t first = in.get_size();
    const std::vector<std::string> inputs = in.get_strings();
    if (inputs.empty()) return;  // Released.
    Done d;
    try {
      d = evaluate(task, static_cast<std::size_t>(first), inputs, threads_, nullptr);
    } catch (...) {
      d = Done{static_cast<std::size_t>(first), {}, std::current_exception(), false};
    }
    evaluated += static_cast<long long>(d.results.size());
    if (exit_after && evaluated >= *exit_after) std::_Exit(1);
    const auto encoded = [&] {
      ByteWriter w;
      w.put_size(id);
      w.put_size(first);
      w.put_strings(d.results);
      w.put_bool(d.error != nullptr);
      if (d.error) {
        w.put_size(kind_of(d.error));
        w.put_string(message_of(d.error));
        w.put_string(session_.host());
      }
      return w.take();
    };
    std::string message = encoded();
    if (message.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      d.results.clear();
      d.error = std::make_exception_ptr(Error(
          "the results of tasks " + std::to_string(first) + " to " +
          std::to_string(first + inputs.size() - 1) + " take " + std::to_string(message.size()) +
          " bytes, more than one MPI message holds (2 GiB): fly fewer tasks at once per rank "
          "(--threads), or keep no trajectories"));
      message = encoded();
    }
    send(message, 0, kResult);
  }
}

}  // namespace smc::cluster
