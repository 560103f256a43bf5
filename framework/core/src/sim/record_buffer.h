#pragma once
// The per-control-sample record of a run, reused between runs. Internal to the simulator.

#include <cstddef>
#include <memory>
#include <utility>

namespace smc::detail {

/// Room for a run's record of u, s and ‖s‖, kept by each thread between runs: a study's
/// thousands of runs reuse one block instead of faulting in fresh pages every run (example 2
/// records 600 KB; fresh pages cost a run launched alone a sixth of its time).
class RecordBuffer {
 public:
  RecordBuffer() { swap_with_spare(); }
  ~RecordBuffer() {
    if (size_ > spare().second) swap_with_spare();  // Keep the larger block for the next run.
  }
  RecordBuffer(const RecordBuffer&) = delete;
  RecordBuffer& operator=(const RecordBuffer&) = delete;

  /// Room for `size` values, uninitialized where new and stale where reused: the caller writes
  /// each value before reading it.
  double* reserve(std::size_t size) {
    if (size_ < size) {
      block_.reset();  // Release before allocating the larger block.
      block_.reset(new double[size]);
      size_ = size;
    }
    return block_.get();
  }

 private:
  using Block = std::pair<std::unique_ptr<double[]>, std::size_t>;
  static Block& spare() {
    thread_local Block kept;
    return kept;
  }
  void swap_with_spare() {
    block_.swap(spare().first);
    std::swap(size_, spare().second);
  }

  std::unique_ptr<double[]> block_;
  std::size_t size_ = 0;
};

}  // namespace smc::detail
