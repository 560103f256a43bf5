// One control sample of example 2: the library controller beside the C that `smc codegen`
// writes for it (built into this binary at build time), in double and in float, on the same 256
// consecutive states and commands of the example's own flight. The ratio generated / library is
// the figure to quote (docs/codegen.md); the aim is <= 50 ns for the host step.

#include <benchmark/benchmark.h>

#include <smc/compose/codegen_job.h>
#include <smc/report/batch.h>

extern "C" {
#include "bm_double.h"
#include "bm_float.h"
}

#include <cmath>
#include <vector>

namespace {

struct Samples {
  smc::compose::SimulationJob job;
  smc::codegen::TestVectors vectors;
};

const Samples& samples() {
  static const Samples s = [] {
    smc::PluginSearchPath path;
    path.folders = {SMC_PLUGIN_DIR};
    Samples out{smc::report::prepare_batch({std::string(SMC_PROJECT_DIR) +
                                            "/plants/aircraft_longitudinal/examples/example2.toml"},
                                           {}, path)
                    .front()
                    .job,
                {}};
    out.vectors = smc::compose::codegen_spec(out.job, "benchmark").vectors;
    return out;
  }();
  return s;
}

void BM_ControllerStep_Library(benchmark::State& state) {
  const Samples& s = samples();
  std::unique_ptr<smc::Controller> c = s.job.make_controller();
  Eigen::VectorXd u(2), sv(2);
  const Eigen::Index count = s.vectors.x.rows();
  std::vector<Eigen::VectorXd> x, r;  // Laid out beforehand, as the generated step's arrays.
  for (Eigen::Index k = 0; k < count; ++k) {
    x.emplace_back(s.vectors.x.row(k).transpose());
    r.emplace_back(s.vectors.r.row(k).transpose());
  }
  const double Ts = s.job.options.dt;
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == x.size()) {
      k = 0;
      c->reset();
    }
    c->sample(x[k], r[k], Ts, u, sv);
    benchmark::DoNotOptimize(u.data());
    ++k;
  }
}
BENCHMARK(BM_ControllerStep_Library);

// The generated step; the first samples are checked against the library's vectors first.
template <typename Real, typename State, void (*Init)(State*),
          int (*Step)(State*, const Real*, const Real*, Real*)>
void generated(benchmark::State& state, double tolerance) {
  const Samples& s = samples();
  const Eigen::Index count = s.vectors.x.rows();
  std::vector<Real> x(static_cast<std::size_t>(count * 8)), r(static_cast<std::size_t>(count));
  for (Eigen::Index k = 0; k < count; ++k) {
    for (int i = 0; i < 8; ++i)
      x[static_cast<std::size_t>(k * 8 + i)] = static_cast<Real>(s.vectors.x(k, i));
    r[static_cast<std::size_t>(k)] = static_cast<Real>(s.vectors.r(k, 0));
  }
  State st;
  Real u[2];
  Init(&st);
  for (Eigen::Index k = 0; k < count; ++k) {
    Step(&st, &x[static_cast<std::size_t>(k * 8)], &r[static_cast<std::size_t>(k)], u);
    for (int j = 0; j < 2; ++j) {
      if (std::abs(static_cast<double>(u[j]) - s.vectors.u(k, j)) >
          tolerance * (1.0 + std::abs(s.vectors.u(k, j)))) {
        state.SkipWithError("the generated step disagrees with the library: rebuild");
        return;
      }
    }
  }
  Init(&st);
  Eigen::Index k = 0;
  for (auto _ : state) {
    if (k == count) {
      k = 0;
      Init(&st);
    }
    Step(&st, &x[static_cast<std::size_t>(k * 8)], &r[static_cast<std::size_t>(k)], u);
    benchmark::DoNotOptimize(u);
    ++k;
  }
}

void BM_ControllerStep_GeneratedDouble(benchmark::State& state) {
  generated<double, bm_double_state, bm_double_init, bm_double_step>(state, 1e-13);
}
BENCHMARK(BM_ControllerStep_GeneratedDouble);

void BM_ControllerStep_GeneratedFloat(benchmark::State& state) {
  generated<float, bm_float_state, bm_float_init, bm_float_step>(state, 1e-4);
}
BENCHMARK(BM_ControllerStep_GeneratedFloat);

}  // namespace
