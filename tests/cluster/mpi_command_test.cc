// `smc montecarlo`, `smc compare` and `smc tune` under mpirun on this machine: the same bytes
// as one process for a seed, a lost rank leaves a file that --resume completes, and a plugin
// that is missing or different on one rank stops the run naming that rank.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cluster/mpi_run.h>
#include <support/sanitized.h>
#include <fstream>
#include <sstream>

namespace smc {
namespace {
namespace mpi_command_test {

using test::read_file;
using test::run_mpi;
using test::run_smc;
using test::sh;
using test::TempDir;
using ::testing::HasSubstr;

const std::string kExe = "'" + std::string(SMC_EXE) + "'";
const std::string kMonteCarlo =
    std::string(SMC_EXAMPLES_DIR) + "/montecarlo_example2.toml --set simulation.dt=0.004 --seed 7";

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(MpiCommand, MonteCarloOnThreeRanksIsTheSingleProcessRunToTheByte) {
  TempDir dir;
  const auto one = dir.path() / "one", three = dir.path() / "three", hybrid = dir.path() / "hybrid";
  const std::string samples = test::kSanitized ? "120" : "240";
  const std::string montecarlo = " montecarlo " + kMonteCarlo + " --samples " + samples;
  const test::CommandResult a = run_smc(montecarlo + " --threads 2 --out " + sh(one));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const test::CommandResult b = run_mpi(3, kExe + montecarlo + " --threads 1 --out " + sh(three));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const test::CommandResult c = run_mpi(3, kExe + montecarlo + " --threads 2 --out " + sh(hybrid));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  for (const char* file : {"samples.csv", "report.md", "montecarlo.json", "run.json"}) {
    const std::string reference = read_file(one / file);
    ASSERT_GT(reference.size(), 100u) << file;
    EXPECT_TRUE(read_file(three / file) == reference) << file << " differs on 3 ranks";
    EXPECT_TRUE(read_file(hybrid / file) == reference) << file << " differs on 3 ranks x 2";
  }
  EXPECT_EQ(lines(read_file(one / "samples.csv")).size(), std::stoul(samples) + 1);
}

TEST(MpiCommand, ALostRankLeavesWholeSamplesAndResumeFinishesTheSameFile) {
  TempDir dir;
  const auto whole = dir.path() / "whole", parts = dir.path() / "parts";
  // Enough samples that the others cannot finish them before mpirun ends the job (each costs
  // ten times more under the sanitizers, and so does the rest of the job: half as many will do).
  const std::string samples = test::kSanitized ? "300" : "600";
  const std::string args =
      " montecarlo " + kMonteCarlo + " --samples " + samples + " --threads 1 --out ";
  const test::CommandResult a = run_smc(args + sh(whole));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const std::string reference = read_file(whole / "samples.csv");
  // Rank 1 ends abruptly (no MPI_Finalize) once it has flown 40 samples.
  const test::CommandResult lost =
      run_mpi(3, kExe + args + sh(parts), "-x SMC_TEST_RANK_EXIT=1:40");
  EXPECT_NE(lost.exit_code, 0);
  EXPECT_THAT(lost.err, HasSubstr("exited"));  // mpirun names the lost process ...
  EXPECT_THAT(lost.err, HasSubstr("],1]"));    // ... by its rank, 1 ([[job,1],1]).
  const std::string kept = read_file(parts / "samples.csv");
  ASSERT_FALSE(kept.empty());
  EXPECT_EQ(kept.back(), '\n');                               // Whole lines only,
  EXPECT_TRUE(reference.compare(0, kept.size(), kept) == 0);  // the first samples of the run,
  EXPECT_LT(kept.size(), reference.size());                   // not all of them.
  EXPECT_FALSE(std::filesystem::exists(parts / "report.md"));
  if (std::filesystem::exists(parts / "interrupted.txt")) {
    EXPECT_THAT(read_file(parts / "interrupted.txt"), HasSubstr("--resume"));
  }
  // Resumed on another number of ranks: the same file as the run that was not interrupted.
  const test::CommandResult resumed = run_mpi(2, kExe + args + sh(parts) + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("missing"));
  EXPECT_TRUE(read_file(parts / "samples.csv") == reference);
  EXPECT_TRUE(read_file(parts / "report.md") == read_file(whole / "report.md"));
  EXPECT_FALSE(std::filesystem::exists(parts / "interrupted.txt"));
}

TEST(MpiCommand, CompareOnThreeRanksIsTheSingleProcessTable) {
  TempDir dir;
  const std::string grid = std::string(SMC_EXAMPLES_DIR) +
                           "/compare_aircraft.toml --set simulation.dt=0.004 "
                           "--set simulation.t_final=" +
                           std::string(test::kSanitized ? "3" : "6") +
                           " --set tune.global_evaluations=6 --set tune.local_evaluations=3";
  const auto one = dir.path() / "one", three = dir.path() / "three";
  const test::CommandResult a = run_smc("compare " + grid + " --threads 2 --out " + sh(one));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const test::CommandResult b =
      run_mpi(3, kExe + " compare " + grid + " --threads 1 --out " + sh(three));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  for (const char* file : {"compare.md", "compare.csv", "compare.json"}) {
    const std::string reference = read_file(one / file);
    ASSERT_GT(reference.size(), 100u) << file;
    EXPECT_TRUE(read_file(three / file) == reference) << file << " differs on 3 ranks";
  }
}

TEST(MpiCommand, TuningOnTwoRanksWritesTheSameTunedFile) {
  TempDir dir;
  const std::string config = std::string(SMC_EXAMPLES_DIR) +
                             "/tune_example2.toml --set simulation.dt=0.004 "
                             "--set tune.global_evaluations=12 --set tune.local_evaluations=6 "
                             "--set tune.noise_realizations=3 --set tune.validation_realizations=4";
  const auto one = dir.path() / "one", two = dir.path() / "two";
  const test::CommandResult a = run_smc("tune " + config + " --out " + sh(one));
  const test::CommandResult b =
      run_mpi(2, kExe + " tune " + config + " --threads 1 --out " + sh(two));
  EXPECT_EQ(a.exit_code == 0, b.exit_code == 0) << a.err << b.err;
  const std::string reference = read_file(one / "tuned.toml");
  ASSERT_GT(reference.size(), 100u) << a.err;
  EXPECT_TRUE(read_file(two / "tuned.toml") == reference);
}

// A node whose file system lacks the plugin, or holds another build of it, on one machine:
// SMC_TEST_FILE_ROOT makes rank 2 look for files under a folder of its own.
TEST(MpiCommand, APluginMissingOrDifferentOnOneRankIsNamedWithTheRank) {
  TempDir dir;
  const std::filesystem::path library = std::filesystem::canonical(
      std::filesystem::path(SMC_PLUGIN_DIR) / "aircraft_longitudinal.so");
  const std::filesystem::path root = dir.path() / "node2";
  std::filesystem::create_directories(root);
  const std::string args = " montecarlo " + kMonteCarlo + " --samples 20 --threads 1";
  const std::string command =
      kExe + args + " : -n 1 -x SMC_TEST_FILE_ROOT=" + sh(root) + " " + kExe + args;
  const test::CommandResult missing = run_mpi(2, command);
  EXPECT_EQ(missing.exit_code, 1) << missing.out;
  EXPECT_THAT(missing.err, HasSubstr("rank 2 ("));
  EXPECT_THAT(missing.err, HasSubstr(library.string() + "' is missing"));
  EXPECT_THAT(missing.err, ::testing::Not(HasSubstr("rank 1 (")));
  // Another build at the same path: one byte more.
  const std::filesystem::path copy = root / library.relative_path();
  std::filesystem::create_directories(copy.parent_path());
  std::filesystem::copy_file(library, copy);
  std::ofstream(copy, std::ios::app | std::ios::binary) << '\0';
  const test::CommandResult differs = run_mpi(2, command);
  EXPECT_EQ(differs.exit_code, 1) << differs.out;
  EXPECT_THAT(differs.err, HasSubstr("rank 2 ("));
  EXPECT_THAT(differs.err, HasSubstr("differs from rank 0's"));
  EXPECT_THAT(differs.err, HasSubstr(std::to_string(std::filesystem::file_size(copy)) + " bytes"));
  EXPECT_EQ(differs.out.find("samples"), std::string::npos);  // Nothing flew.
}

// Rank 2 given another plant (MPMD): its preparation fails, and every rank stops with its
// message, printed once by rank 0.
TEST(MpiCommand, APluginThatFailsToLoadOnOneRankStopsTheRunWithThatRanksMessage) {
  const std::string args = " montecarlo " + kMonteCarlo + " --samples 20 --threads 1";
  const test::CommandResult r = run_mpi(
      2, kExe + args + " : -n 1 " + kExe + args + " --set 'plant.plugin=\"no_such_plant\"'");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_THAT(r.err, HasSubstr("rank 2 ("));
  EXPECT_THAT(r.err, HasSubstr("no_such_plant"));
  EXPECT_EQ(r.out.find("samples"), std::string::npos);  // Nothing flew.
}

// Rank 2 started with another seed (MPMD): the ranks would fly another plan; refused.
TEST(MpiCommand, ARankThatPreparedAnotherJobStopsTheRun) {
  const std::string args = " montecarlo " + std::string(SMC_EXAMPLES_DIR) +
                           "/montecarlo_example2.toml --samples 20 --threads 1 --seed ";
  const test::CommandResult r = run_mpi(2, kExe + args + "7 : -n 1 " + kExe + args + "8");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_THAT(r.err, HasSubstr("rank 2 prepared another job than rank 0"));
  EXPECT_EQ(r.out.find("samples"), std::string::npos);  // Nothing flew.
}

TEST(MpiCommand, ACommandThatDoesNotSpreadIsRefusedOnSeveralRanks) {
  const test::CommandResult r =
      run_mpi(2, kExe + " design " + std::string(SMC_EXAMPLES_DIR) + "/example2.toml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("smc design runs in one process, not on 2 ranks"));
  EXPECT_EQ(r.out.find("sliding"), std::string::npos);  // Nothing designed.
}

}  // namespace mpi_command_test
}  // namespace
}  // namespace smc
