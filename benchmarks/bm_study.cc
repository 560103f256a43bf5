// The study API's unit of work: one metrics-only evaluation of the paper's example 2 with a
// changed rho, design included, on a plant loaded once. Quote it against
// BM_Baseline_HandWrittenAircraftLoop (bm_simulate.cc) from the same run.

#include <benchmark/benchmark.h>

#include <smc/plugin_loader.h>
#include <smc/study/evaluate.h>

namespace {

const smc::study::PreparedProblem& example2() {
  static const smc::study::PreparedProblem prepared = [] {
    smc::study::Problem p;
    p.law.parameters.set("lambda", Eigen::VectorXd(Eigen::Vector2d(-3.0, -3.0)));
    p.law.parameters.set("rho", 10.0);
    p.smoothing.parameters.set("delta", 0.5);
    p.tracked_outputs = {"h"};
    p.reference = smc::study::Choice{"ramp_hold", {}};
    p.reference->parameters.set("rate", 50.0);
    p.reference->parameters.set("hold_after", 4.0);
    p.simulation.t_final = 15.0;
    p.simulation.dt = 1e-3;
    smc::PluginSearchPath path;
    path.folders = {SMC_PLUGIN_DIR};
    return smc::study::PreparedProblem(smc::load_plant("aircraft_longitudinal", {}, path), p);
  }();
  return prepared;
}

void BM_StudyEvaluation(benchmark::State& state) {
  const smc::study::PreparedProblem& prepared = example2();
  const std::shared_ptr<smc::Plant> plant = prepared.make_plant();
  double rho = 10.0;
  for (auto _ : state) {
    rho = rho == 10.0 ? 9.5 : 10.0;  // A changed rho every evaluation.
    const smc::study::Evaluation e =
        smc::study::evaluate(prepared, {{"reaching.rho", rho}}, *plant);
    if (!e.result.completed()) state.SkipWithError(e.result.message.c_str());
    benchmark::DoNotOptimize(e.result.metrics.duration);
  }
}
BENCHMARK(BM_StudyEvaluation)->Unit(benchmark::kMillisecond);

}  // namespace
