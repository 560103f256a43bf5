// The design chain of paper example 2 (BM_DesignAircraftLqr) cut into its stages, each timed
// alone on the inputs the chain hands it: where the chain's time goes. The stages' sum is close
// to the chain's time (the rest is design_controller's own checks and the Design it fills).
// Quote each against BM_Baseline_HamiltonianSchur from the same run.

#include <benchmark/benchmark.h>

#include <smc/core/design.h>
#include <smc/core/feedforward.h>
#include <smc/core/law_design.h>
#include <smc/core/reaching_law.h>
#include <smc/core/unit_vector_law.h>
#include <smc/designers/lqr.h>
#include <smc/linalg/care.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/regular_form.h>
#include <smc/linalg/schur.h>
#include <smc/plugin_loader.h>
#include <Eigen/Cholesky>
#include <memory>
#include <optional>

namespace {

// The inputs of each stage, from one run of the chain.
struct Stages {
  smc::LinearModel model;
  std::unique_ptr<smc::ReachingLaw> law;
  smc::LqrDesigner designer{Eigen::MatrixXd::Identity(8, 8)};
  smc::linalg::RegularForm rf;
  smc::Surface surface;
  smc::Design design;
  Eigen::MatrixXd H;  // the tracked output h
  // The reduced CARE LqrDesigner solves.
  Eigen::MatrixXd Astar, A12, Qstar, Q22;
};

const Stages& stages() {
  static const Stages s = [] {
    Stages st;
    smc::PluginSearchPath path;
    path.folders = {SMC_PLUGIN_DIR};
    st.model = smc::load_plant("aircraft_longitudinal", {}, path).plant->linear_model();
    st.law = smc::make_unit_vector_reaching(Eigen::Vector2d(-3.0, -3.0).asDiagonal(), 10.0);
    smc::DesignOptions options;
    options.tracked_outputs = {"h"};
    st.design = smc::design_controller(st.model, st.designer, *st.law, options);
    st.rf = st.design.regular_form;
    st.surface = st.design.surface;
    st.H = st.design.feedforward->H;
    // As LqrDesigner::design forms them (Q = I, so its scale is 1).
    const Eigen::Index m = st.rf.m(), r = st.rf.n() - m;
    const Eigen::MatrixXd Qt = st.rf.T * st.rf.T.transpose();
    st.Q22 = Qt.bottomRightCorner(m, m);
    st.Q22 = 0.5 * (st.Q22 + st.Q22.transpose()).eval();
    const Eigen::MatrixXd Q22inv_Q21 = st.Q22.llt().solve(Qt.bottomLeftCorner(m, r));
    st.Qstar = Qt.topLeftCorner(r, r) - Qt.topRightCorner(r, m) * Q22inv_Q21;
    st.Qstar = 0.5 * (st.Qstar + st.Qstar.transpose()).eval();
    st.Astar = st.rf.A11 - st.rf.A12 * Q22inv_Q21;
    st.A12 = st.rf.A12;
    return st;
  }();
  return s;
}

void BM_DesignStage_RegularForm(benchmark::State& state) {
  const Stages& s = stages();
  for (auto _ : state) {
    smc::linalg::RegularForm rf = smc::linalg::regular_form(s.model.A, s.model.B);
    benchmark::DoNotOptimize(rf.T.data());
  }
}
BENCHMARK(BM_DesignStage_RegularForm);

// LqrDesigner::design: the weights in regular-form coordinates, the CARE, K and the surface.
void BM_DesignStage_LqrSurface(benchmark::State& state) {
  const Stages& s = stages();
  for (auto _ : state) {
    smc::Surface surface = s.designer.design(s.rf);
    benchmark::DoNotOptimize(surface.G.data());
  }
}
BENCHMARK(BM_DesignStage_LqrSurface);

// The CARE inside it alone (n = 6, m = 2: a 12×12 Hamiltonian).
void BM_DesignStage_Care(benchmark::State& state) {
  const Stages& s = stages();
  for (auto _ : state) {
    smc::linalg::CareSolution sol = smc::linalg::care(s.Astar, s.A12, s.Qstar, s.Q22);
    benchmark::DoNotOptimize(sol.X.data());
  }
}
BENCHMARK(BM_DesignStage_Care);

// The unit-vector law's terms: Λ1..3, Θ, P1 (a 2×2 Lyapunov equation), L, M, N.
void BM_DesignStage_UnitVectorLaw(benchmark::State& state) {
  const Stages& s = stages();
  const std::optional<smc::UncertaintyBounds> none;
  for (auto _ : state) {
    smc::LawDesign law = s.law->design(smc::LawDesignContext{s.model, s.rf, s.surface, none});
    benchmark::DoNotOptimize(law.matrices.data());
  }
}
BENCHMARK(BM_DesignStage_UnitVectorLaw);

// eig(A + B L), 8×8, and the reaching identity's residual.
void BM_DesignStage_ClosedLoop(benchmark::State& state) {
  const Stages& s = stages();
  const smc::Design& d = s.design;
  for (auto _ : state) {
    const Eigen::MatrixXd closed = s.model.A + s.model.B * d.L;
    Eigen::VectorXcd poles = smc::linalg::sorted_by_real_part(smc::linalg::eigenvalues(closed));
    double residual =
        smc::reaching_identity_residual(s.model.A, s.model.B, d.surface.G, d.L, d.Phi);
    benchmark::DoNotOptimize(poles.data());
    benchmark::DoNotOptimize(residual);
  }
}
BENCHMARK(BM_DesignStage_ClosedLoop);

// The command-generator feedforward of h: [A B; H 0]⁺ [0; I] (9×10, by QR).
void BM_DesignStage_Feedforward(benchmark::State& state) {
  const Stages& s = stages();
  for (auto _ : state) {
    smc::Feedforward f = smc::command_generator_feedforward(s.model.A, s.model.B, s.H, s.design.L);
    benchmark::DoNotOptimize(f.F.data());
  }
}
BENCHMARK(BM_DesignStage_Feedforward);

}  // namespace
