#include <smc/base/parallel.h>

#include <algorithm>
#ifdef __linux__
#include <sched.h>
#endif
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace smc {

std::size_t default_threads() {
#ifdef __linux__
  // The CPUs this process may run on: fewer than the machine's under taskset, a batch
  // scheduler, or an MPI launcher that binds each rank.
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    return std::max(1, CPU_COUNT(&set));
  }
#endif
  return std::max(1u, std::thread::hardware_concurrency());
}

void parallel_for(std::size_t n, const std::function<void(std::size_t)>& task,
                  std::size_t threads) {
  if (threads == 0) threads = default_threads();
  threads = std::min(threads, n);
  std::vector<std::exception_ptr> failures(n);
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        task(i);
      } catch (...) {
        failures[i] = std::current_exception();
      }
    }
  };
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool(threads - 1);
    for (std::thread& t : pool) t = std::thread(worker);
    worker();  // The calling thread works too.
    for (std::thread& t : pool) t.join();
  }
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
}

}  // namespace smc
