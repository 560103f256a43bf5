#pragma once
/// @file progress.h
/// Progress of a long command on a terminal: a bar for a batch, the share of simulated time for
/// one long run, with the seconds elapsed. Nothing is drawn when standard error is not a
/// terminal, nor during the first two seconds, so short commands and pipelines stay silent.

#include <chrono>
#include <mutex>
#include <string>

namespace smc::output {

class Progress {
 public:
  /// `what` names the work ("reproduce", "simulate"); `items` is the count of the batch.
  Progress(std::string what, std::size_t items);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// `done` items finished, the current one (`label`) `fraction` of the way. Thread-safe.
  void update(std::size_t done, double fraction, const std::string& label);

  /// Clears the line (also on destruction).
  void finish();

 private:
  std::string what_;
  std::size_t items_;
  bool terminal_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  std::mutex mutex_;
};

}  // namespace smc::output
