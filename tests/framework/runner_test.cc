// ThreadRunner: every result delivered once, in index order, on the calling thread, whatever
// the thread count; a stop leaves a prefix; the lowest failing index is what throws.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/base/runner.h>
#include <chrono>
#include <thread>

namespace smc {
namespace {

// Tasks of uneven cost, so that later indices often finish first.
std::string slow_square(std::size_t i, const std::string& input) {
  std::this_thread::sleep_for(std::chrono::microseconds((i * 7919) % 13 * 40));
  return input + std::to_string(i * i);
}

TEST(ThreadRunner, DeliversEveryResultOnceInOrderOnTheCallingThread) {
  for (std::size_t threads : {1u, 2u, 5u}) {
    const ThreadRunner runner(threads);
    std::vector<std::size_t> order;
    std::vector<std::string> results;
    const std::thread::id caller = std::this_thread::get_id();
    bool on_caller = true;
    const bool complete = runner.map(
        10, 210, slow_square, [](std::size_t i) { return "in" + std::to_string(i) + ":"; },
        [&](std::size_t i, std::string&& r) {
          on_caller = on_caller && std::this_thread::get_id() == caller;
          order.push_back(i);
          results.push_back(std::move(r));
        });
    EXPECT_TRUE(complete);
    ASSERT_EQ(order.size(), 200u) << threads;
    EXPECT_TRUE(on_caller);
    for (std::size_t k = 0; k < order.size(); ++k) {
      EXPECT_EQ(order[k], 10 + k);
      EXPECT_EQ(results[k],
                "in" + std::to_string(10 + k) + ":" + std::to_string((10 + k) * (10 + k)));
    }
  }
}

TEST(ThreadRunner, AnEmptyRangeDeliversNothing) {
  const ThreadRunner runner(3);
  int calls = 0;
  EXPECT_TRUE(runner.map(5, 5, slow_square, {}, [&](std::size_t, std::string&&) { ++calls; }));
  EXPECT_EQ(calls, 0);
}

TEST(ThreadRunner, AStopLeavesAPrefixAndReturnsFalse) {
  for (std::size_t threads : {1u, 3u}) {
    const ThreadRunner runner(threads);
    std::atomic<bool> stop{false};
    std::size_t next = 0;
    const bool complete = runner.map(
        0, 500, slow_square, {},
        [&](std::size_t i, std::string&&) {
          EXPECT_EQ(i, next++);
          if (i == 40) stop = true;
        },
        &stop);
    EXPECT_FALSE(complete);
    EXPECT_GE(next, 41u);
    EXPECT_LT(next, 500u);
  }
}

TEST(ThreadRunner, TheLowestFailingIndexThrowsAfterItsPrefix) {
  for (std::size_t threads : {1u, 4u}) {
    const ThreadRunner runner(threads);
    std::size_t delivered = 0;
    const Runner::Task task = [](std::size_t i, const std::string& in) {
      if (i == 30 || i == 31 || i == 90) throw InvalidArgument("task " + std::to_string(i));
      return slow_square(i, in);
    };
    try {
      (void)runner.map(0, 100, task, {}, [&](std::size_t, std::string&&) { ++delivered; });
      ADD_FAILURE() << "no exception";
    } catch (const InvalidArgument& e) {  // The task's own type.
      EXPECT_STREQ(e.what(), "task 30");
    }
    EXPECT_EQ(delivered, 30u);
  }
}

}  // namespace
}  // namespace smc
