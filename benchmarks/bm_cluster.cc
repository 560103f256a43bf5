// Monte Carlo over MPI ranks against the threaded single process, measured together:
// `smc montecarlo` (the shipped aircraft Monte Carlo, metrics only) as a user runs it, whole,
// process start, plugin load and preparation included. Arguments: ranks (0: no mpirun),
// threads per rank, samples. The MPI overhead per sample is the difference of the marginal
// costs, (T(4000) - T(1000)) / 3000, of a 2-rank and a 2-thread run, in wall and in CPU time
// (cpu_s: every process it started): benchmarks/mpi_scaling.py computes them, and the
// efficiency of 1, 2 and 4 ranks, from this benchmark's JSON. Run it with repetitions,
// randomly interleaved (the command of docs/benchmarks.md), so that the machine's load falls alike
// on all.

#include <benchmark/benchmark.h>

#include <sys/resource.h>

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
  // The CPU time of the processes it starts (every rank, mpirun too): less at the mercy of
  // the other jobs on a shared machine than the wall time.
  const auto children_cpu = [] {
    rusage u{};
    getrusage(RUSAGE_CHILDREN, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  };
  double cpu = 0.0;
  for (auto _ : state) {
    const double before = children_cpu();
    if (std::system(command.c_str()) != 0) state.SkipWithError(("failed: " + command).c_str());
    cpu += children_cpu() - before;
  }
  state.counters["cpu_s"] = benchmark::Counter(cpu, benchmark::Counter::kAvgIterations);
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MonteCarloProcess)
    ->ArgNames({"ranks", "threads", "samples"})
    ->ArgsProduct({{0}, {2}, {1000, 4000}})
    ->ArgsProduct({{1}, {2}, {1000, 4000}})
    ->ArgsProduct({{2}, {1}, {1000, 4000}})
    ->ArgsProduct({{4}, {1}, {1000, 4000}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
