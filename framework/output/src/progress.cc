#include <smc/output/progress.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace smc::output {

Progress::Progress(std::string what, std::size_t items)
    : what_(std::move(what)),
      items_(std::max<std::size_t>(items, 1)),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

Progress::~Progress() {
  finish();
}

void Progress::update(std::size_t done, double fraction, const std::string& label) {
  if (!terminal_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < std::chrono::seconds(2) || now - last_ < std::chrono::milliseconds(100)) {
    return;
  }
  last_ = now;
  const double share = std::clamp(
      (static_cast<double>(done) + std::clamp(fraction, 0.0, 1.0)) / static_cast<double>(items_),
      0.0, 1.0);
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(std::lround(share * kWidth));
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, ' ');
  std::string line = "\r" + what_ + " [" + bar + "] " +
                     std::to_string(static_cast<int>(std::lround(100.0 * share))) + "%";
  if (items_ > 1) line += " " + std::to_string(done) + "/" + std::to_string(items_);
  line +=
      " " +
      std::to_string(static_cast<long long>(std::chrono::duration<double>(now - start_).count())) +
      " s";
  if (!label.empty()) line += " " + label.substr(0, 30);
  line += "\033[K";  // Clear what a longer line left.
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (drawn_) {
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    drawn_ = false;
  }
}

}  // namespace smc::output
