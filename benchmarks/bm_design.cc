// Design-chain benchmarks. Figures are quoted as ratios to BM_Baseline_* measured in the same
// run (docs/concepts.md, "Benchmarks"), because these machines are shared and noisy.

#include <benchmark/benchmark.h>

#include <smc/core/design.h>
#include <smc/core/reaching_law.h>
#include <smc/designers/lqr.h>
#include <smc/designers/pole_placement.h>
#include <smc/linalg/care.h>
#include <smc/linalg/place.h>
#include <smc/linalg/regular_form.h>
#include <smc/plugin_loader.h>
#include <Eigen/Eigenvalues>
#include <random>

namespace {

smc::LinearModel aircraft_model() {
  static const smc::LinearModel model = [] {
    smc::PluginSearchPath path;
    path.folders = {SMC_PLUGIN_DIR};
    return smc::load_plant("aircraft_longitudinal", {}, path).plant->linear_model();
  }();
  return model;
}

const smc::ReachingLaw& example2_law() {
  static const std::unique_ptr<smc::ReachingLaw> law =
      smc::make_unit_vector_reaching(Eigen::Vector2d(-3.0, -3.0).asDiagonal(), 10.0);
  return *law;
}

smc::DesignOptions example2_options() {
  smc::DesignOptions options;
  options.tracked_outputs = {"h"};
  return options;
}

// The whole chain of paper example 2: regular form, LQR surface, L, M, N, P1 and F_F.
void BM_DesignAircraftLqr(benchmark::State& state) {
  const smc::LinearModel model = aircraft_model();
  const smc::DesignOptions options = example2_options();
  const smc::LqrDesigner designer(Eigen::MatrixXd::Identity(8, 8));
  for (auto _ : state) {
    smc::Design d = smc::design_controller(model, designer, example2_law(), options);
    benchmark::DoNotOptimize(d.L.data());
  }
}
BENCHMARK(BM_DesignAircraftLqr);

// The same chain with the sliding poles placed at the LQR design's poles.
void BM_DesignAircraftPolePlacement(benchmark::State& state) {
  const smc::LinearModel model = aircraft_model();
  const smc::DesignOptions options = example2_options();
  const smc::LqrDesigner lqr(Eigen::MatrixXd::Identity(8, 8));
  const Eigen::VectorXcd poles =
      smc::design_controller(model, lqr, example2_law(), options).surface.sliding_poles;
  const smc::PolePlacementDesigner designer(poles);
  for (auto _ : state) {
    smc::Design d = smc::design_controller(model, designer, example2_law(), options);
    benchmark::DoNotOptimize(d.L.data());
  }
}
BENCHMARK(BM_DesignAircraftPolePlacement);

// Baseline: one Eigen complex Schur decomposition of the 12x12 Hamiltonian the LQR surface
// needs, the largest single step of the chain.
void BM_Baseline_HamiltonianSchur(benchmark::State& state) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  const Eigen::MatrixXd H = Eigen::MatrixXd::NullaryExpr(12, 12, [&] { return normal(rng); });
  for (auto _ : state) {
    Eigen::ComplexSchur<Eigen::MatrixXcd> schur(H.cast<std::complex<double>>());
    benchmark::DoNotOptimize(schur.matrixT().data());
  }
}
BENCHMARK(BM_Baseline_HamiltonianSchur);

// The reduced CARE of example 2 as LqrDesigner::design forms it: with Q = I the regular-form
// weights are Q* = I (r×r), Q22 = I (m×m) and A* = A11, so care(A11, A12, I, I) (n = 6, m = 2).
struct CareExample2 {
  Eigen::MatrixXd A, B, Q, R;
};
const CareExample2& care_example2() {
  static const CareExample2 problem = [] {
    const smc::LinearModel model = aircraft_model();
    const smc::linalg::RegularForm rf = smc::linalg::regular_form(model.A, model.B);
    const Eigen::Index r = rf.A11.rows(), m = rf.A12.cols();
    return CareExample2{rf.A11, rf.A12, Eigen::MatrixXd::Identity(r, r),
                        Eigen::MatrixXd::Identity(m, m)};
  }();
  return problem;
}

void run_care_example2(benchmark::State& state, smc::linalg::CareMethod method) {
  const CareExample2& p = care_example2();
  smc::linalg::CareOptions options;
  options.method = method;
  for (auto _ : state) {
    smc::linalg::CareSolution sol = smc::linalg::care(p.A, p.B, p.Q, p.R, options);
    benchmark::DoNotOptimize(sol.X.data());
  }
}

// The default method (CareMethod::kAuto: the SDA on this problem) and the Schur method forced.
void BM_CareExample2(benchmark::State& state) {
  run_care_example2(state, smc::linalg::CareMethod::kAuto);
}
BENCHMARK(BM_CareExample2);

void BM_CareExample2_Schur(benchmark::State& state) {
  run_care_example2(state, smc::linalg::CareMethod::kSchur);
}
BENCHMARK(BM_CareExample2_Schur);

// Scaling of the two designer kernels on random systems of n states and n/10 + 1 inputs.
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> random_system(int n, int m) {
  std::mt19937 rng(42);
  std::normal_distribution<double> normal;
  const Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); });
  const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(n, m, [&] { return normal(rng); });
  return {A, B};
}

void BM_Care(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto [A, B] = random_system(n, n / 10 + 1);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(B.cols(), B.cols());
  for (auto _ : state) {
    auto sol = smc::linalg::care(A, B, Q, R);
    benchmark::DoNotOptimize(sol.X.data());
  }
}
BENCHMARK(BM_Care)->Arg(8)->Arg(20)->Arg(60)->Unit(benchmark::kMicrosecond);

void BM_Place(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto [A, B] = random_system(n, n / 10 + 1);
  Eigen::VectorXcd poles(n);
  for (int i = 0; i < n; ++i) poles(i) = -1.0 - 5.0 * i / n;  // distinct, in [-1, -6)
  for (auto _ : state) {
    try {
      auto result = smc::linalg::place(A, B, poles);
      benchmark::DoNotOptimize(result.K.data());
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
  }
}
BENCHMARK(BM_Place)->Arg(8)->Arg(20)->Arg(60)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
