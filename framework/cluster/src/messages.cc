#include "messages.h"

#include <mpi.h>
#include <smc/base/error.h>
#include <smc/base/parallel.h>
#include <limits>
#include <stdexcept>

namespace smc::cluster::detail {

// One MPI message holds at most INT_MAX bytes.
int message_size(const std::string& bytes) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw Error("a message of " + std::to_string(bytes.size()) +
                " bytes is more than one MPI message holds (2 GiB): fly fewer tasks at once "
                "per rank (--threads), or keep no trajectories");
  }
  return static_cast<int>(bytes.size());
}

void Outbox::post(std::string bytes, int to, Tag tag) {
  reap();
  sending_.emplace_back(MPI_REQUEST_NULL, std::move(bytes));
  auto& [request, data] = sending_.back();
  MPI_Isend(data.data(), message_size(data), MPI_BYTE, to, tag, MPI_COMM_WORLD, &request);
}

bool Outbox::reap() {
  for (auto it = sending_.begin(); it != sending_.end();) {
    int done = 0;
    MPI_Test(&it->first, &done, MPI_STATUS_IGNORE);
    it = done ? sending_.erase(it) : std::next(it);
  }
  return sending_.empty();
}

void send(const std::string& bytes, int to, Tag tag) {
  MPI_Send(bytes.data(), message_size(bytes), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

Kind kind_of(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const InvalidArgument&) {
    return kInvalidArgument;
  } catch (const ConfigError&) {
    return kConfigError;
  } catch (const Error&) {
    return kError;
  } catch (...) {
    return kOther;
  }
}

std::exception_ptr remote_error(std::uint64_t kind, const std::string& what) {
  switch (kind) {
    case kInvalidArgument:
      return std::make_exception_ptr(InvalidArgument(what));
    case kConfigError:
      return std::make_exception_ptr(ConfigError(what));
    case kError:
      return std::make_exception_ptr(Error(what));
    default:
      return std::make_exception_ptr(std::runtime_error(what));
  }
}

// A waiting message from `from` (MPI_ANY_SOURCE for any), received whole; none if none waits.
std::optional<std::string> try_receive(int from, int& source, int& tag) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::string bytes(static_cast<std::size_t>(count), '\0');
  MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  source = status.MPI_SOURCE;
  tag = status.MPI_TAG;
  return bytes;
}

// Evaluates tasks [first, first + count) on `threads` threads; results up to the first that
// threw or was skipped.
Done evaluate(const Runner::Task& task, std::size_t first, const std::vector<std::string>& inputs,
              std::size_t threads, const std::atomic<bool>* stop) {
  const std::size_t n = inputs.size();
  std::vector<std::string> results(n);
  std::vector<std::exception_ptr> errors(n);
  std::vector<char> ran(n, 0);
  parallel_for(
      n,
      [&](std::size_t i) {
        if (stop != nullptr && stop->load()) return;
        try {
          results[i] = task(first + i, inputs[i]);
        } catch (...) {
          errors[i] = std::current_exception();
        }
        ran[i] = 1;
      },
      threads);
  Done d;
  d.first = first;
  for (std::size_t i = 0; i < n; ++i) {
    if (errors[i]) {
      d.error = errors[i];
      break;
    }
    if (!ran[i]) {
      d.skipped = true;
      break;
    }
    d.results.push_back(std::move(results[i]));
  }
  return d;
}

std::string message_of(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

ChunkThread::ChunkThread(const Runner::Task& task, std::size_t threads,
                         const std::atomic<bool>* stop)
    : task_(task), threads_(threads), stop_(stop), thread_([this] { run(); }) {}

ChunkThread::~ChunkThread() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  thread_.join();
}

void ChunkThread::push(Chunk chunk) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(chunk));
  }
  wake_.notify_all();
}

std::vector<std::pair<ChunkThread::Chunk, Done>> ChunkThread::take(
    std::chrono::microseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (timeout.count() > 0) wake_.wait_for(lock, timeout, [&] { return !done_.empty(); });
  std::vector<std::pair<Chunk, Done>> out;
  out.swap(done_);
  return out;
}

void ChunkThread::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return quit_ || !queue_.empty(); });
    if (queue_.empty()) return;
    Chunk chunk = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    Done d;
    try {
      d = evaluate(task_, chunk.first, chunk.inputs, threads_, stop_);
    } catch (...) {  // Not a task's: the evaluation itself (no thread, no memory).
      d = Done{chunk.first, {}, std::current_exception(), false};
    }
    lock.lock();
    done_.emplace_back(std::move(chunk), std::move(d));
    wake_.notify_all();
  }
}

}  // namespace smc::cluster::detail
