// The study API: a Problem described in C++ flies like the same problem read from TOML, an
// override changes exactly what it names, and a metrics-only run keeps no trajectory.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/nearest.h>
#include <smc/core/metric_paths.h>
#include <smc/study/evaluate.h>

#include <smc/compose/config.h>
#include <smc/compose/simulate_config.h>

#include "support/real_plugins.h"

namespace smc {
namespace {
namespace study_test {

using ::testing::HasSubstr;

// The paper's example 2 (plants/aircraft_longitudinal/examples/example2.toml) without a file.
study::Problem example2() {
  study::Problem p;
  p.designer = {"lqr", {}};
  p.law = {"unit_vector", {}};
  p.law.parameters.set("lambda", Eigen::VectorXd(Eigen::Vector2d(-3.0, -3.0)));
  p.law.parameters.set("rho", 10.0);
  p.smoothing = {"unit_vector_delta", {}};
  p.smoothing.parameters.set("delta", 0.5);
  p.nonlinear_on = NonlinearOn::kState;  // The paper's Eq. 21.
  p.tracked_outputs = {"h"};
  p.reference = study::Choice{"ramp_hold", {}};
  p.reference->parameters.set("rate", 50.0);
  p.reference->parameters.set("hold_after", 4.0);
  p.simulation.t_final = 15.0;
  p.simulation.dt = 0.001;
  return p;
}

const study::PreparedProblem& prepared() {
  static const study::PreparedProblem p(
      load_plant("aircraft_longitudinal", {}, test::real_plugins()), example2());
  return p;
}

std::vector<std::pair<std::string, std::optional<double>>> values(const Metrics& m) {
  std::vector<std::pair<std::string, std::optional<double>>> out;
  visit_metrics(m, [&](const std::vector<std::string>& path, std::optional<double> v) {
    out.emplace_back(join(path, "."), v);
  });
  return out;
}

TEST(Study, AProblemInCodeFliesLikeTheSameProblemFromToml) {
  const compose::Config config = compose::Config::from_file(
      std::string(SMC_PROJECT_DIR) + "/plants/aircraft_longitudinal/examples/example2.toml");
  compose::SimulationJob job = compose::prepare_simulation(config, test::real_plugins());
  // `smc simulate` also takes the whole run's spectrum (a second FFT), which the study API's
  // MetricOptions leave out unless asked: compare like with like.
  ASSERT_TRUE(job.metrics.spectral_run);
  job.metrics.spectral_run = false;
  const SimulationResult from_toml = compose::run_simulation(job);
  const study::Evaluation e = study::evaluate(prepared(), {}, study::Log::kTrajectory);
  ASSERT_TRUE(e.result.completed()) << e.result.message;
  EXPECT_EQ(e.design.L, job.design->design.L);
  EXPECT_EQ(values(e.result.metrics), values(from_toml.metrics));
  EXPECT_EQ(e.result.trajectory.data, from_toml.trajectory.data);
}

TEST(Study, AMetricsOnlyRunKeepsNoTrajectoryAndTheSameMetrics) {
  const study::Evaluation logged = study::evaluate(prepared(), {}, study::Log::kTrajectory);
  const study::Evaluation bare = study::evaluate(prepared(), {}, study::Log::kMetricsOnly);
  EXPECT_GT(logged.result.trajectory.data.rows(), 1000);
  EXPECT_EQ(bare.result.trajectory.data.rows(), 0);
  EXPECT_EQ(values(bare.result.metrics), values(logged.result.metrics));
}

TEST(Study, AnOverrideChangesWhatItNamesAndNothingElse) {
  const study::Evaluation base = study::evaluate(prepared(), {});
  const study::Evaluation lower = study::evaluate(prepared(), {{"reaching.rho", 5.0}});
  EXPECT_EQ(base.design.law.scalar("rho"), 10.0);
  EXPECT_EQ(lower.design.law.scalar("rho"), 5.0);
  // ρ enters only the nonlinear term: the surface and the linear part do not move.
  EXPECT_EQ(lower.design.surface.G, base.design.surface.G);
  EXPECT_EQ(lower.design.L, base.design.L);
  EXPECT_NE(lower.result.metrics.inputs[0].total_variation_rate,
            base.result.metrics.inputs[0].total_variation_rate);
  // The prepared problem itself is unchanged.
  EXPECT_EQ(prepared().problem().law.parameters.scalar("rho"), 10.0);
  // A different Λ3* moves L: G (A + B L) = Λ3* G.
  const study::Evaluation faster =
      study::evaluate(prepared(), {{"reaching.lambda", Eigen::VectorXd(Eigen::Vector2d(-5, -5))}});
  const LinearModel& m = prepared().model();
  const Eigen::MatrixXd G = faster.design.surface.G;
  EXPECT_LT((G * (m.A + m.B * faster.design.L) - (-5.0) * G).norm(), 1e-9 * G.norm() * 10);
}

TEST(Study, BadOverridesAreNamed) {
  EXPECT_THROW((void)study::evaluate(prepared(), {{"reachin.rho", 1.0}}), InvalidArgument);
  try {
    (void)study::evaluate(prepared(), {{"reaching.rhoo", 1.0}});
    FAIL() << "no throw";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.component(), "unit_vector");
    EXPECT_THAT(e.detail(), HasSubstr("did you mean 'rho'?"));
  }
  try {
    (void)study::evaluate(prepared(), {{"smoothing.delta", -1.0}});
    FAIL() << "no throw";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "delta");
  }
}

TEST(Study, EachInstanceFliesOnItsOwn) {
  const std::shared_ptr<Plant> a = prepared().make_plant();
  const std::shared_ptr<Plant> b = prepared().make_plant();
  ASSERT_NE(a.get(), b.get());
  ASSERT_NE(a.get(), prepared().plant().plant.get());
  const study::Evaluation ea = study::evaluate(prepared(), {{"reaching.rho", 3.0}}, *a);
  const study::Evaluation eb = study::evaluate(prepared(), {{"reaching.rho", 3.0}}, *b);
  EXPECT_EQ(values(ea.result.metrics), values(eb.result.metrics));
}

TEST(Study, PreparationRefusesWhatCannotFly) {
  study::Problem p = example2();
  p.tracked_outputs = {"hh"};
  try {
    study::PreparedProblem bad(load_plant("aircraft_longitudinal", {}, test::real_plugins()), p);
    FAIL() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'h'?"));
  }
  p = example2();
  p.law.name = "super_twisting";  // Without its k1, k2.
  EXPECT_THROW(
      study::PreparedProblem(load_plant("aircraft_longitudinal", {}, test::real_plugins()), p),
      ParameterError);
}

}  // namespace study_test
}  // namespace
}  // namespace smc
