// Every reaching law of the registry, built from its declared example on the example plant
// (the double integrator of support/component_examples.h): the design's linear part satisfies
// the reaching identity G (A + B L) = Φ G, so that the linear part alone gives s' = Φ s, and
// the designed loop flies to the origin.

#include <gtest/gtest.h>

#include <smc/core/reaching_law.h>
#include <smc/core/simulation.h>
#include <smc/core/smoothing.h>
#include <smc/study/evaluate.h>

#include "support/component_examples.h"

namespace smc {
namespace {
namespace reaching_identity_test {

TEST(ReachingLaws, EveryLawsLinearPartSatisfiesTheReachingIdentity) {
  test::ExamplePlant plant;
  plant.configure({});
  const LinearModel model = test::example_model();
  ASSERT_FALSE(reaching_laws().empty());
  for (const ReachingLawComponent& law : reaching_laws()) {
    SCOPED_TRACE(law.info.name);
    study::Problem problem;
    problem.law = {law.info.name, test::example_of(law)};
    // A law of the sampled model only (discrete_equivalent) is flown on it.
    if (law.build(problem.law.parameters, 1)->sampled_only()) {
      problem.discretization = Discretization::kExplicit;
    }
    problem.smoothing.parameters =
        test::example_of(find_component(smoothings(), problem.smoothing.name, "smoothing"));
    const Design d = study::design_problem(problem, model);
    const Eigen::MatrixXd lhs = d.surface.G * (d.model.A + d.model.B * d.L);
    const Eigen::MatrixXd rhs = d.Phi * d.surface.G;
    EXPECT_LT((lhs - rhs).norm() / (1.0 + rhs.norm() + d.surface.G.norm() * d.model.A.norm()),
              1e-13);

    const std::unique_ptr<Controller> controller = study::make_controller(problem, d);
    SimulationOptions options;
    options.t_final = 10.0;
    options.dt = test::kExampleDt;
    options.x0 = Eigen::Vector2d(1.0, 0.0);
    const SimulationResult r = simulate(plant, *controller, {}, options);
    ASSERT_TRUE(r.completed()) << r.message;
    const auto& data = r.trajectory.data;
    EXPECT_LT(std::abs(data(data.rows() - 1, 1)), 0.05) << "x1 did not come to the origin";
  }
}

}  // namespace reaching_identity_test
}  // namespace
}  // namespace smc
