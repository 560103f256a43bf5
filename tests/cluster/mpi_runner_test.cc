// MpiRunner under mpirun on this machine (--oversubscribe): results in index order whatever
// rank computed them, a task's exception reaches rank 0 with its message, a stop leaves a
// prefix and the runner usable.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cluster/mpi_run.h>

namespace smc {
namespace {
namespace mpi_runner_test {

using ::testing::HasSubstr;

test::CommandResult probe(int ranks, const std::string& args) {
  return test::run_mpi(ranks, "'" + std::string(SMC_RUNNER_PROBE) + "' " + args);
}

TEST(MpiRunner, DeliversEveryResultInOrderFromEveryRank) {
  const test::CommandResult r = probe(3, "order 1");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("ok order: 1000 results from 3 ranks"));
}

TEST(MpiRunner, RanksWithSeveralThreadsDeliverInOrder) {
  const test::CommandResult r = probe(2, "order 3");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("ok order: 1000 results from 2 ranks"));
}

TEST(MpiRunner, ATaskThatThrowsStopsTheMapWithItsMessage) {
  const test::CommandResult r = probe(3, "throw 1");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("ok throw: 37 results"));
  EXPECT_THAT(r.out, HasSubstr("task 37 refuses"));
}

TEST(MpiRunner, AStopLeavesAPrefixAndTheNextMapRuns) {
  const test::CommandResult r = probe(3, "stop 1");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("ok stop: 2300 results"));
}

}  // namespace mpi_runner_test
}  // namespace
}  // namespace smc
