// The perturbation terms of Eq. 21: measurement noise as specified (standard deviation,
// spectrum through the autocorrelation, bias, reproducible by seed) and disturbances whose
// effect on a pure integrator is known in closed form.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "simulation/sim_test_util.h"
#include "support/expect.h"

namespace smc {
namespace {
namespace perturbation_test {

using ::testing::HasSubstr;

// ẋ = 0 (x stays 0) under the fixed law u = x_measured: u is the measurement noise itself.
std::string noise_config(const std::string& noise) {
  return R"(
[plant]
plugin = "linear"
[plant.params]
A = [[0.0]]
B = [[0.0]]
[controller]
kind = "fixed"
L = [[1.0]]
M = [[1.0]]
N = [[0.0]]
rho = 0.0
delta = 1.0
[simulation]
t_final = 200.0
dt = 0.001
[simulation.noise]
)" + noise;
}

Eigen::VectorXd seen(const std::string& noise) {
  const compose::SimulationJob job = test::job_from_text(noise_config(noise));
  const SimulationResult r = compose::run_simulation(job);
  EXPECT_TRUE(r.completed()) << r.message;
  return r.trajectory.data.col(2);  // t, x1, u1, ...
}

double autocorrelation(const Eigen::VectorXd& w, int lag) {
  const Eigen::VectorXd c = w.array() - w.mean();
  const Eigen::Index n = c.size() - lag;
  return c.head(n).dot(c.tail(n)) / c.squaredNorm();
}

TEST(MeasurementNoise, HasTheSpecifiedDeviationAndFirstOrderSpectrum) {
  const Eigen::VectorXd w = seen("std = [0.5]\nbandwidth_hz = 5.0\nseed = 7\n");
  const double sd = std::sqrt((w.array() - w.mean()).square().mean());
  // 200 s of a 5 Hz Gauss-Markov process: about 6000 independent samples.
  EXPECT_NEAR(sd, 0.5, 0.5 * 0.05);
  EXPECT_NEAR(w.mean(), 0.0, 0.05);
  const double a = std::exp(-2.0 * M_PI * 5.0 * 0.001);
  for (int lag : {1, 10, 50}) EXPECT_NEAR(autocorrelation(w, lag), std::pow(a, lag), 0.03) << lag;
}

TEST(MeasurementNoise, WithoutABandwidthIsWhiteAtTheControlRate) {
  const Eigen::VectorXd w = seen("std = [2.0]\nseed = 3\n");
  EXPECT_NEAR(std::sqrt((w.array() - w.mean()).square().mean()), 2.0, 0.02);
  for (int lag : {1, 2, 7}) EXPECT_NEAR(autocorrelation(w, lag), 0.0, 0.01) << lag;
}

TEST(MeasurementNoise, IsTheSameForASeedAndDiffersForAnother) {
  const Eigen::VectorXd a = seen("std = [0.5]\nbandwidth_hz = 5.0\nseed = 7\n");
  const Eigen::VectorXd b = seen("std = [0.5]\nbandwidth_hz = 5.0\nseed = 7\n");
  const Eigen::VectorXd c = seen("std = [0.5]\nbandwidth_hz = 5.0\nseed = 8\n");
  EXPECT_EQ(a, b);
  EXPECT_GT((a - c).cwiseAbs().maxCoeff(), 0.1);
}

TEST(MeasurementNoise, ABiasShiftsWhatTheControllerSees) {
  const Eigen::VectorXd w = seen("bias = [0.25]\n");
  EXPECT_EQ(w.minCoeff(), 0.25);
  EXPECT_EQ(w.maxCoeff(), 0.25);
}

TEST(MeasurementNoise, BadSpecificationsAreRefusedAtTheirKey) {
  const auto refused = [](const std::string& noise) {
    return test::message_of([&] { (void)test::job_from_text(noise_config(noise)); });
  };
  EXPECT_THAT(refused("std = [-1.0]\n"),
              HasSubstr("simulation.noise.std: a standard deviation must be >= 0"));
  EXPECT_THAT(refused("std = [1.0, 2.0]\n"), HasSubstr("has 2 entries for 1 state;"));
  EXPECT_THAT(refused("std = { y = 1.0 }\n"), HasSubstr("no state named 'y'"));
  EXPECT_THAT(refused("bandwidth_hz = -2\n"), HasSubstr("simulation.noise.bandwidth_hz"));
  EXPECT_THAT(refused("seed = 1.5\n"), HasSubstr("simulation.noise.seed"));
  EXPECT_THAT(refused("sdt = [1.0]\n"), HasSubstr("std"));
}

// ẋ = u + v with u = 0: x(T) = ∫ v, exact for a step under RK4.
std::string disturbance_config(const std::string& disturbance) {
  return R"(
[plant]
plugin = "linear"
[plant.params]
A = [[0.0, 0.0], [0.0, 0.0]]
B = [[1.0], [0.0]]
[controller]
kind = "fixed"
L = [[0.0, 0.0]]
M = [[1.0, 0.0]]
N = [[0.0, 0.0]]
rho = 0.0
delta = 1.0
[simulation]
t_final = 10.0
dt = 0.01
[simulation.disturbance]
)" + disturbance;
}

TEST(Disturbance, AStepOnAnInputOrThroughCIntegratesToItsArea) {
  {
    const compose::SimulationJob job = test::job_from_text(
        disturbance_config("input = \"u1\"\nkind = \"step\"\nvalue = 0.3\nstart = 4.0\n"));
    const SimulationResult r = compose::run_simulation(job);
    ASSERT_TRUE(r.completed());
    // Within one step's share of the jump: the RK4 stage at t = 4 already sees it.
    EXPECT_NEAR(r.metrics.states[0].final, 0.3 * 6.0, 0.3 * 0.01);
    EXPECT_EQ(r.metrics.states[1].final, 0.0);
    EXPECT_EQ(r.trajectory.data.col(3).cwiseAbs().maxCoeff(), 0.0);  // u as commanded: 0.
  }
  {
    const compose::SimulationJob job = test::job_from_text(disturbance_config(
        "C = [0.0, 2.0]\nkind = \"sine\"\namplitude = 1.0\nfrequency_hz = 0.25\n"));
    const SimulationResult r = compose::run_simulation(job);
    ASSERT_TRUE(r.completed());
    // x2 = 2 ∫ sin(π t / 2) dt = (4 / π)(1 − cos(π t / 2)), which is 0 at t = 8 and 8/π at 10.
    EXPECT_NEAR(r.metrics.states[1].final, 8.0 / M_PI, 1e-7);
    EXPECT_EQ(r.metrics.states[0].final, 0.0);
  }
}

TEST(Disturbance, BadSpecificationsAreRefusedAtTheirKey) {
  const auto refused = [](const std::string& d) {
    return test::message_of([&] { (void)test::job_from_text(disturbance_config(d)); });
  };
  EXPECT_THAT(refused("kind = \"step\"\nvalue = 1.0\n"), HasSubstr("give input"));
  EXPECT_THAT(refused("input = \"u1\"\nC = [1.0, 0.0]\nkind = \"step\"\nvalue = 1.0\n"),
              HasSubstr("both input and C"));
  EXPECT_THAT(refused("input = \"u2\"\nkind = \"step\"\nvalue = 1.0\n"),
              HasSubstr("no input named 'u2'"));
  EXPECT_THAT(refused("C = [1.0]\nkind = \"step\"\nvalue = 1.0\n"),
              HasSubstr("has 1 entry for 2 states"));
  EXPECT_THAT(refused("input = \"u1\"\nkind = \"stepp\"\nvalue = 1.0\n"),
              HasSubstr("did you mean 'step'"));
}

}  // namespace perturbation_test
}  // namespace
}  // namespace smc
