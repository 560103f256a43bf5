// Integral sliding mode ([surface] integral_sliding = true) on the Edwards-Spurgeon aircraft
// (the `linear` plugin: 5 states, 2 inputs): σ is zero at the first sample and stays inside
// the boundary layer from 100 random initial states, and under a matched disturbance the state
// follows the nominal disturbance-free closed loop ẋ = (A + B L) x, integrated independently
// here, where the conventional surface deviates while it reaches.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/integral_sliding.h>
#include <smc/core/reference.h>
#include <smc/study/evaluate.h>
#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "support/real_plugins.h"

namespace smc {
namespace {
namespace integral_sliding_test {

using ::testing::HasSubstr;

// plants/linear/examples/es_aircraft.toml without a file.
LoadedPlant aircraft() {
  ParameterSet p;
  p.set("A", Eigen::MatrixXd{{0.0, 0.0, 1.74, 0.08, 0.59},
                             {0.0, -1.99, -13.41, -18.95, -3.6},
                             {0.0, 1.0, -1.74, -0.08, -0.59},
                             {0.0, 0.0, 0.0, -20.0, 0.0},
                             {0.0, 0.0, 0.0, 0.0, -20.0}});
  p.set("B", Eigen::MatrixXd{{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {20.0, 0.0}, {0.0, 20.0}});
  return load_plant("linear", p, test::real_plugins());
}

constexpr double kDelta = 0.01;  // The boundary layer of the unit vector.

study::Problem regulate(bool integral_sliding, const Eigen::VectorXd& x0) {
  study::Problem p;
  p.designer = {"pole_placement", {}};
  // −2 and the pair −1 ± 1j (a complex entry stands for the pair).
  p.designer.parameters.set(
      "poles", Eigen::VectorXcd(Eigen::Vector2cd(-2.0, std::complex<double>(-1.0, 1.0))));
  p.law = {"unit_vector", {}};
  p.law.parameters.set("lambda", Eigen::VectorXd(Eigen::Vector2d(-5.0, -5.0)));
  p.law.parameters.set("rho", 2.0);
  p.smoothing = {"unit_vector_delta", {}};
  p.smoothing.parameters.set("delta", kDelta);
  p.integral_sliding = integral_sliding;
  p.simulation.t_final = 5.0;
  p.simulation.dt = 1e-3;
  p.simulation.x0 = x0;
  p.simulation.output_every = 1;
  return p;
}

// A constant matched disturbance of `size` on the first input.
Disturbance matched(double size) {
  ParameterSet step;
  step.set("value", size);
  return {find_component(references(), "step", "signal").build(step), 0, {}};
}

struct Flown {
  Eigen::MatrixXd x;      // rows: samples, cols: states
  Eigen::MatrixXd sigma;  // rows: samples, cols: sliding variables
  Design design;
};

Flown fly(const study::Problem& p) {
  const study::PreparedProblem prepared(aircraft(), p);
  study::Evaluation e = study::evaluate(prepared, {}, study::Log::kTrajectory);
  EXPECT_TRUE(e.result.completed()) << e.result.message;
  const Trajectory& t = e.result.trajectory;
  const auto col = [&](const std::string& name) {
    for (std::size_t j = 0; j < t.columns.size(); ++j) {
      if (t.columns[j] == name) return static_cast<Eigen::Index>(j);
    }
    ADD_FAILURE() << "no column " << name;
    return Eigen::Index{0};
  };
  Flown f{Eigen::MatrixXd(t.data.rows(), 5), Eigen::MatrixXd(t.data.rows(), 2), e.design};
  const std::vector<std::string> states = {"x1", "x2", "x3", "x4", "x5"};
  for (int j = 0; j < 5; ++j) f.x.col(j) = t.data.col(col(states[static_cast<std::size_t>(j)]));
  f.sigma.col(0) = t.data.col(col("s1"));
  f.sigma.col(1) = t.data.col(col("s2"));
  return f;
}

TEST(IntegralSliding, SigmaIsZeroFromTheFirstSampleFor100RandomStates) {
  std::mt19937 gen(20261224);
  std::normal_distribution<double> normal(0.0, 0.2);
  double worst = 0.0, conventional_worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    Eigen::VectorXd x0(5);
    for (int i = 0; i < 5; ++i) x0(i) = normal(gen);
    study::Problem p = regulate(true, x0);
    p.simulation.t_final = 2.0;  // The regulation's transient (slowest pole -1).
    const Flown ism = fly(p);
    EXPECT_EQ(ism.sigma.row(0).norm(), 0.0) << "sample 0, state " << x0.transpose();
    worst = std::max(worst, ism.sigma.rowwise().norm().maxCoeff());
    p = regulate(false, x0);
    p.simulation.t_final = 0.01;  // Only where the conventional surface starts matters here.
    const Flown plain = fly(p);
    conventional_worst = std::max(conventional_worst, plain.sigma.row(0).norm());
  }
  // Inside the boundary layer throughout, where the conventional surface starts far outside.
  EXPECT_LT(worst, 1e-2 * kDelta) << "max |sigma| over every run (measured 1e-5)";
  EXPECT_GT(conventional_worst, 100.0 * kDelta);
}

TEST(IntegralSliding, AMatchedDisturbanceLeavesTheNominalTrajectory) {
  const Eigen::VectorXd x0 = (Eigen::VectorXd(5) << 0.2, -0.1, 0.15, 0.0, 0.0).finished();
  study::Problem ism = regulate(true, x0), plain = regulate(false, x0);
  // The disturbance needs 10 of the gain in s-units (|G B d| = 20 · 0.5); where σ settles
  // is set by the boundary layer, |P1 σ| = δ · 10 / (ρ − 10), and the sampled loop's
  // stability by Ts ρ |P1| / δ < 2: a sample of 10 µs lets δ be 4e-5, so σ stays near 1e-4.
  for (study::Problem* p : {&ism, &plain}) {
    p->law.parameters.set("rho", 40.0);
    p->smoothing.parameters.set("delta", 4e-5);
    p->simulation.dt = 1e-5;
    p->simulation.t_final = 2.5;       // Reaching and the disturbance's transient.
    p->simulation.output_every = 100;  // Logged every millisecond.
    p->simulation.disturbance = matched(0.5);
  }
  const Flown with = fly(ism);
  const Flown conventional = fly(plain);
  // The nominal closed loop of u_0 = L x from x0, by the matrix exponential at each logged t.
  const Design& d = with.design;
  const Eigen::MatrixXd Acl = d.model.A + d.model.B * d.L;
  double scale = 0.0, ism_off = 0.0, conventional_off = 0.0;
  for (Eigen::Index k = 0; k < with.x.rows(); ++k) {
    const double t = 1e-3 * static_cast<double>(k);
    const Eigen::VectorXd nominal = (Acl * t).exp() * x0;
    scale = std::max(scale, nominal.cwiseAbs().maxCoeff());
    ism_off = std::max(ism_off, (with.x.row(k).transpose() - nominal).cwiseAbs().maxCoeff());
    const Eigen::VectorXd own = conventional.x.row(k).transpose();
    conventional_off = std::max(conventional_off, (own - nominal).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(ism_off / scale, 1e-3) << "integral sliding, relative to the nominal; max |sigma| "
                                   << with.sigma.cwiseAbs().maxCoeff();
  EXPECT_GT(conventional_off / scale, 1e-2) << "the conventional surface, while reaching";
}

TEST(IntegralSliding, RefusesALawThatLeavesTheLinearPartUnstable) {
  // σ stays at zero, so u0 = L x flies alone: constant_rate's Φ = 0 leaves A + B L with poles
  // at 0, and the plant would never converge.
  study::Problem p = regulate(true, Eigen::VectorXd::Zero(5));
  p.law = {"constant_rate", {}};
  p.law.parameters.set("k", 10.0);
  try {
    const study::PreparedProblem prepared(aircraft(), p);
    FAIL() << "a law with a singular Phi was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "integral_sliding");
    EXPECT_THAT(e.what(), HasSubstr("constant_rate"));
    EXPECT_THAT(e.what(), HasSubstr("Hurwitz"));
  }
  // The same law on the conventional surface is designed and flown.
  p.integral_sliding = false;
  EXPECT_NO_THROW((void)study::PreparedProblem(aircraft(), p));
}

TEST(IntegralSliding, RefusesIntegralAction) {
  study::Problem p = regulate(true, Eigen::VectorXd::Zero(5));
  p.integral = true;
  p.tracked_outputs = {"x1"};
  p.designer.parameters.set(
      "poles", Eigen::VectorXcd(Eigen::Vector3cd(-2.0, std::complex<double>(-1.0, 1.0), -3.0)));
  try {
    const study::PreparedProblem prepared(aircraft(), p);
    FAIL() << "integral sliding with integral action was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "integral_sliding");
    EXPECT_THAT(e.what(), HasSubstr("integral action"));
  }
  p.integral_sliding = false;
  EXPECT_NO_THROW((void)study::PreparedProblem(aircraft(), p));
}

TEST(IntegralSliding, RefusesASchedule) {
  study::Problem p = regulate(true, Eigen::VectorXd::Zero(5));
  const study::PreparedProblem prepared(aircraft(), regulate(false, Eigen::VectorXd::Zero(5)));
  std::vector<ScheduledDesign> two(2);
  two[0].design = two[1].design = prepared.design();
  two[1].sigma = 1.0;
  try {
    (void)study::make_controller(p, prepared.design(), two);
    FAIL() << "a schedule was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("no gain schedule"));
  }
}

}  // namespace integral_sliding_test
}  // namespace
}  // namespace smc
