// Growth of the whole LQR-surface design chain (smc::design_controller, as BM_DesignAircraftLqr)
// with the plant size: random stabilizable systems of n states and m = n/8 + 1 inputs.
// benchmarks/fit_growth.py fits the exponent k of time ~ n^k from --benchmark_format=json.

#include <benchmark/benchmark.h>

#include <smc/core/design.h>
#include <smc/core/reaching_law.h>
#include <smc/designers/lqr.h>
#include <cmath>
#include <memory>
#include <random>
#include <string>

namespace {

// A ~ N(0, 1/n) (spectral radius about 1), B ~ N(0, 1): controllable with probability one.
smc::LinearModel random_model(int n, int m) {
  std::mt19937 rng(20240601u + static_cast<unsigned>(n));
  std::normal_distribution<double> normal;
  const double scale = 1.0 / std::sqrt(static_cast<double>(n));
  smc::LinearModel model;
  model.A = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return scale * normal(rng); });
  model.B = Eigen::MatrixXd::NullaryExpr(n, m, [&] { return normal(rng); });
  for (int i = 0; i < n; ++i) model.state_names.push_back("x" + std::to_string(i));
  for (int j = 0; j < m; ++j) model.input_names.push_back("u" + std::to_string(j));
  return model;
}

// Why the design is not a success, or empty: finite gains, a Hurwitz closed loop, the reaching
// identity and the Riccati equation at rounding level.
std::string design_failure(const smc::Design& d) {
  if (!d.L.allFinite() || !d.surface.G.allFinite()) return "non-finite gains";
  if (!(d.closed_loop_poles.real().maxCoeff() < 0.0)) return "closed loop not Hurwitz";
  if (!(d.identity_residual < 1e-8)) {
    return "reaching identity residual " + std::to_string(d.identity_residual);
  }
  for (const auto& [name, value] : d.surface.diagnostics) {
    if (name == "riccati_residual" && !(value < 1e-8)) {
      return "riccati residual " + std::to_string(value);
    }
  }
  if (!d.feedforward || !(d.feedforward->residual < 1e-8)) return "no feedforward";
  return {};
}

void BM_DesignRandom(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int m = n / 8 + 1;
  const smc::LinearModel model = random_model(n, m);
  const smc::LqrDesigner designer(Eigen::MatrixXd::Identity(n, n));
  const auto law = smc::make_unit_vector_reaching(-3.0 * Eigen::MatrixXd::Identity(m, m), 10.0);
  smc::DesignOptions options;
  options.tracked_outputs = {"x0"};
  try {
    const std::string failure =
        design_failure(smc::design_controller(model, designer, *law, options));
    if (!failure.empty()) {
      state.SkipWithError(("n = " + std::to_string(n) + ": " + failure).c_str());
      return;
    }
  } catch (const std::exception& e) {
    state.SkipWithError(("n = " + std::to_string(n) + ": " + e.what()).c_str());
    return;
  }
  for (auto _ : state) {
    smc::Design d = smc::design_controller(model, designer, *law, options);
    benchmark::DoNotOptimize(d.L.data());
  }
  state.SetComplexityN(n);
  state.counters["m"] = m;
}
BENCHMARK(BM_DesignRandom)
    ->RangeMultiplier(2)
    ->Range(8, 256)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNCubed);

}  // namespace
