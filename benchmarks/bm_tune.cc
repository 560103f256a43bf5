// The search of the shipped tuning (plants/aircraft_longitudinal/examples/tune_example2.toml:
// three scenarios, four variables, its default budget) on one noise realization, without the
// validation and cliff check that follow it (the file asks for 32 realizations: 32 times the
// flights), from the prepared job to the tuned point, so that it stays comparable. Quote it
// against BM_Baseline_HandWrittenAircraftLoop (bm_simulate.cc) from the same run: one
// hand-written simulation of the same aircraft.

#include <benchmark/benchmark.h>

#include <smc/compose/config.h>
#include <smc/compose/tune_run.h>
#include <smc/report/tune_files.h>
#include <smc/report/tune_report.h>
#include <smc/report/tuned_toml.h>

namespace {

void BM_TuneAircraft(benchmark::State& state) {
  smc::PluginSearchPath path;
  path.folders = {SMC_PLUGIN_DIR};
  const smc::compose::Config config = smc::compose::Config::from_file(
      std::string(SMC_PROJECT_DIR) + "/plants/aircraft_longitudinal/examples/tune_example2.toml");
  smc::compose::TuneJob job = smc::compose::prepare_tune(config, path);
  job.setup.spec.realizations = 1;
  job.setup.spec.validation = 0;
  job.setup.spec.cliffs = false;
  double flights = 0.0, flying = 0.0, total = 0.0, evaluations = 0.0;
  for (auto _ : state) {
    const smc::study::TuneResult r = smc::compose::run_tune(job);
    if (!r.best.feasible) state.SkipWithError("the shipped tuning found no feasible point");
    evaluations = r.evaluations;
    // Every point flies each scenario on its realizations; then the validation flights.
    std::size_t per_point = 0, validation = 0;
    for (const auto& f : r.best.flights) per_point += f.size();
    if (r.validation) {
      for (const auto& s : r.validation->scenarios) validation += s.flights;
    }
    flights = static_cast<double>(
        (static_cast<std::size_t>(r.evaluations) + 1 + r.sensitivity.size() + r.moves.size()) *
            per_point +
        validation);
    flying += r.flight_seconds;
    total += r.seconds;
  }
  state.counters["evaluations"] = evaluations;
  state.counters["flights"] = flights;
  state.counters["flying_share"] = total > 0.0 ? flying / total : 0.0;
}
BENCHMARK(BM_TuneAircraft)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

}  // namespace
