// The nonlinear cart-pole under a sliding-mode controller designed on the framework's numerical
// linearization (the plugin has no analytic model).

#include <gtest/gtest.h>

#include <smc/core/linearize.h>
#include <cmath>

#include "sim_test_util.h"
#include "support/reference.h"

namespace smc {
namespace {
namespace pendulum_test {

TEST(Pendulum, StabilizesFromAVisibleInitialAngle) {
  for (double theta0 : {0.3, 0.6}) {
    const compose::SimulationJob job =
        test::example_job("inverted_pendulum/examples/stabilize.toml",
                          {"simulation.initial_state.theta=" + std::to_string(theta0)});
    const SimulationResult r = compose::run_simulation(job);
    ASSERT_TRUE(r.completed()) << r.message;
    EXPECT_NEAR(test::state_max(r, "theta"), theta0, 1e-12);
    // Upright and at rest at the end of the 10 s.
    const auto last = r.trajectory.data.row(r.trajectory.data.rows() - 1);
    EXPECT_LT(std::abs(last(3)), 1e-3) << "theta at t_final, theta0 = " << theta0;
    EXPECT_LT(std::abs(last(4)), 1e-2) << "theta_dot at t_final";
    // The force acting never exceeds the plant's limit.
    const Eigen::Index actual = static_cast<Eigen::Index>(r.trajectory.columns.size()) - 1;
    EXPECT_LE(r.trajectory.data.col(actual).cwiseAbs().maxCoeff(), 10.0);
  }
}

TEST(Pendulum, TheDesignModelIsTheLinearizationAboutUpright) {
  const compose::SimulationJob job = test::example_job("inverted_pendulum/examples/stabilize.toml");
  const LinearModel direct =
      linearize(*job.plant.plant, Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(1));
  EXPECT_LT((job.design->design.model.A - direct.A).norm(), 1e-12);
  // Upright is unstable in open loop: one eigenvalue in the right half plane.
  EXPECT_GT(smc::test::ref::eigenvalues(direct.A).real().maxCoeff(), 1.0);
}

}  // namespace pendulum_test
}  // namespace
}  // namespace smc
