// The shipped Monte Carlo (plants/aircraft_longitudinal/examples/montecarlo_example2.toml: 13
// derivatives each within +-20%, 15-s samples at 1 ms, metrics only), on the machine's threads:
// samples per second of wall time. Quote it against BM_Baseline_HandWrittenAircraftLoop
// (bm_simulate.cc) from the same run: the target is 1,000 samples/s on 2 cores.

#include <benchmark/benchmark.h>

#include <smc/base/parallel.h>

#include <smc/compose/config.h>
#include <smc/compose/montecarlo_run.h>
#include <smc/report/montecarlo_files.h>
#include <smc/report/montecarlo_report.h>

namespace {

void BM_MonteCarloAircraft(benchmark::State& state) {
  smc::PluginSearchPath path;
  path.folders = {SMC_PLUGIN_DIR};
  const smc::compose::Config config = smc::compose::Config::from_file(
      std::string(SMC_PROJECT_DIR) +
      "/plants/aircraft_longitudinal/examples/montecarlo_example2.toml");
  const std::size_t samples = static_cast<std::size_t>(state.range(0));
  const smc::compose::MonteCarloJob job =
      smc::compose::prepare_montecarlo(config, path, samples, std::nullopt, 0);
  if (!job.flights->direct()) state.SkipWithError("the samples do not fly by the short route");
  for (auto _ : state) {
    std::vector<smc::study::SampleRecord> records;
    if (!smc::study::run_samples(job.spec, records)) state.SkipWithError("stopped");
    benchmark::DoNotOptimize(records.data());
  }
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = static_cast<double>(smc::default_threads());
}
BENCHMARK(BM_MonteCarloAircraft)->Arg(400)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
