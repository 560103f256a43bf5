#pragma once
/// @file parallel.h
/// The one thread pool of smc: independent tasks over a few threads, results by index, so
/// that the outcome never depends on the thread count.

#include <smc/base/export.h>
#include <cstddef>
#include <functional>

namespace smc {

/// The threads a study uses when the caller gives 0: the CPUs this process may run on (its
/// affinity: an MPI rank bound to one core gets 1), at least 1.
SMC_API std::size_t default_threads();

/// Runs task(0), ..., task(n − 1) on at most `threads` threads (0: default_threads()), each
/// index exactly once, and returns when all are done. With one thread, or n ≤ 1, the tasks run
/// in order on the calling thread.
/// @throws the exception of the lowest index that threw, after every task has finished.
SMC_API void parallel_for(std::size_t n, const std::function<void(std::size_t)>& task,
                          std::size_t threads = 0);

}  // namespace smc
