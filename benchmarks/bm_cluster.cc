// Monte Carlo over MPI ranks against the threaded single process, measured together:
// `smc montecarlo` (the shipped aircraft Monte Carlo, metrics only) as a user runs it, whole,
// process start, plugin load and preparation included. Arguments: ranks (0: no mpirun),
// threads per rank, samples. The MPI overhead per sample is the difference of the marginal
// costs, (T(4000) - T(1000)) / 3000, of a 2-rank and a 2-thread run: benchmarks/mpi_scaling.py
// computes it, and the efficiency of 1, 2 and 4 ranks, from this benchmark's JSON.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

namespace {

void BM_MonteCarloProcess(benchmark::State& state) {
  const long ranks = state.range(0), threads = state.range(1), samples = state.range(2);
  std::string command;
  if (ranks > 0 && std::string(SMC_MPIEXEC).empty()) {
    state.SkipWithError("smc was built without MPI (install libopenmpi-dev and rebuild)");
    return;
  }
  if (ranks > 0) {
    // The benchmark may run as root (CI): OpenMPI's documented variables, for this command.
    command = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '" +
              std::string(SMC_MPIEXEC) + "' --oversubscribe --bind-to none -n " +
              std::to_string(ranks) + " ";
  }
  command += "'" + std::string(SMC_EXE) + "' montecarlo '" + std::string(SMC_PROJECT_DIR) +
             "/plants/aircraft_longitudinal/examples/montecarlo_example2.toml' --samples " +
             std::to_string(samples) + " --threads " + std::to_string(threads) +
             " > /dev/null 2>&1";
  for (auto _ : state) {
    if (std::system(command.c_str()) != 0) state.SkipWithError(("failed: " + command).c_str());
  }
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MonteCarloProcess)
    ->ArgNames({"ranks", "threads", "samples"})
    ->ArgsProduct({{0}, {2}, {1000, 4000}})
    ->ArgsProduct({{1}, {2}, {1000, 4000}})
    ->ArgsProduct({{2}, {1}, {1000, 4000}})
    ->ArgsProduct({{4}, {1}, {1000, 4000}})
    ->Iterations(3)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
