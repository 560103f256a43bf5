// What gain scheduling costs in flight: the shipped maglev move from 3 mm to 19 mm and back
// (plants/maglev/examples/), 35,000 RK4 steps at 0.1 ms with a 500 Hz controller, metrics
// only. BM_SimulateMaglevOneDesign flies the 11 mm design alone; BM_SimulateMaglevScheduled
// interpolates nine designs (operating point, L, G, (G B)^-1, F, X_ss) at every control
// sample. Quote the second against the first from the same run.

#include <benchmark/benchmark.h>

#include <smc/compose/config.h>
#include <smc/compose/simulate_config.h>

namespace {

void fly(benchmark::State& state, const char* example) {
  smc::PluginSearchPath path;
  path.folders = {SMC_PLUGIN_DIR};
  const smc::compose::Config config = smc::compose::Config::from_file(
      std::string(SMC_PROJECT_DIR) + "/plants/maglev/examples/" + example);
  smc::compose::SimulationJob job = smc::compose::prepare_simulation(config, path);
  job.options.log_trajectory = false;
  job.metrics.spectral = false;
  for (auto _ : state) {
    const smc::SimulationResult result = smc::compose::run_simulation(job);
    if (!result.completed()) state.SkipWithError("the flight did not complete");
    benchmark::DoNotOptimize(result.metrics.duration);
  }
}

void BM_SimulateMaglevOneDesign(benchmark::State& state) {
  fly(state, "large_range.toml");
}
BENCHMARK(BM_SimulateMaglevOneDesign)->Unit(benchmark::kMillisecond);

void BM_SimulateMaglevScheduled(benchmark::State& state) {
  fly(state, "large_range_scheduled.toml");
}
BENCHMARK(BM_SimulateMaglevScheduled)->Unit(benchmark::kMillisecond);

}  // namespace
