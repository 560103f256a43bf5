#include <smc/base/runner.h>

#include <smc/base/parallel.h>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace smc {

ThreadRunner::ThreadRunner(std::size_t threads)
    : threads_(threads == 0 ? default_threads() : threads) {}

bool ThreadRunner::map(std::size_t first, std::size_t last, const Task& task, const Input& input,
                       const Deliver& deliver, const std::atomic<bool>* stop) const {
  const auto stopped = [stop] { return stop != nullptr && stop->load(); };
  const std::size_t n = last > first ? last - first : 0;
  const auto run = [&](std::size_t i) {
    const std::size_t index = first + i;
    return task(index, input ? input(index) : std::string());
  };
  if (threads_ <= 1 || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) {
      if (stopped()) return false;
      deliver(first + i, run(i));
    }
    return true;
  }
  // Workers take the next index; this thread delivers the finished prefix as it grows.
  enum : char { kPending, kDone, kFailed };
  std::vector<std::string> results(n);
  std::vector<std::exception_ptr> errors(n);
  std::vector<char> state(n, kPending);
  std::mutex mutex;
  std::condition_variable finished;
  std::size_t next = 0, running = 0;
  bool abort = false;
  const auto worker = [&] {
    std::unique_lock<std::mutex> lock(mutex);
    while (!abort && next < n && !stopped()) {
      const std::size_t i = next++;
      ++running;
      lock.unlock();
      char outcome = kDone;
      std::string result;
      try {
        result = run(i);
      } catch (...) {
        errors[i] = std::current_exception();
        outcome = kFailed;
      }
      lock.lock();
      results[i] = std::move(result);
      state[i] = outcome;
      abort = abort || outcome == kFailed;  // No new task after a failure.
      --running;
      finished.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < std::min(threads_, n); ++t) pool.emplace_back(worker);
  std::size_t delivered = 0;
  std::exception_ptr failure;
  {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      while (delivered < n && state[delivered] == kDone) {
        std::string result = std::move(results[delivered]);
        const std::size_t index = first + delivered++;
        lock.unlock();
        try {
          deliver(index, std::move(result));
        } catch (...) {
          failure = std::current_exception();
        }
        lock.lock();
        if (failure) {
          abort = true;
          break;
        }
      }
      if (failure) break;
      if (delivered < n && state[delivered] == kFailed) {
        failure = errors[delivered];
        break;
      }
      // Done when everything is delivered, or when nothing runs and nothing more will start.
      if (delivered == n || (running == 0 && (abort || stopped() || next == n))) break;
      finished.wait_for(lock, std::chrono::milliseconds(50));
    }
  }
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return delivered == n;
}

}  // namespace smc
