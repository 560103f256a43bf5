// Reaching laws, smoothing and controllers composed from configuration: the formulas and the
// errors of bad configurations (the identity every law's linear part satisfies is
// tests/components/reaching_identity_test.cc, over the registry).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <cmath>

#include <smc/compose/simulate_config.h>
#include "sim_test_util.h"
#include "support/expect.h"

namespace smc {
namespace {
namespace composition_test {

using ::testing::HasSubstr;

TEST(Smoothing, PrimitivesMatchTheirDefinitions) {
  const auto none = make_no_smoothing();
  const auto delta = make_unit_vector_delta(0.5);
  const auto sat = make_saturation(0.5);
  const auto th = make_tanh(0.5);
  // Unit vector of |v| = 2 and of |v| = 0.1.
  EXPECT_DOUBLE_EQ(none->unit_gain(2.0), 0.5);
  EXPECT_DOUBLE_EQ(none->unit_gain(0.0), 0.0);
  EXPECT_DOUBLE_EQ(delta->unit_gain(2.0), 1.0 / 2.5);
  EXPECT_DOUBLE_EQ(sat->unit_gain(2.0), 0.5);
  EXPECT_DOUBLE_EQ(sat->unit_gain(0.1), 2.0);  // Inside the layer: v / φ.
  EXPECT_NEAR(th->unit_gain(2.0), std::tanh(4.0) / 2.0, 1e-15);
  EXPECT_NEAR(th->unit_gain(1e-9), 2.0, 1e-12);  // The limit 1/ε, no 0/0.
  // Componentwise signs.
  EXPECT_EQ(none->sign(-3.0), -1.0);
  EXPECT_EQ(none->sign(0.0), 0.0);
  EXPECT_DOUBLE_EQ(delta->sign(1.5), 1.5 / 2.0);
  EXPECT_DOUBLE_EQ(sat->sign(0.25), 0.5);
  EXPECT_DOUBLE_EQ(sat->sign(-7.0), -1.0);
  EXPECT_DOUBLE_EQ(th->sign(0.25), std::tanh(0.5));
  // At v = 0 every scheme gives g = 0, even with the smallest width: ρ g v stays 0, not NaN.
  for (const auto& tiny : {make_unit_vector_delta(1e-308), make_saturation(1e-308),
                           make_tanh(1e-308), make_no_smoothing()}) {
    EXPECT_EQ(tiny->unit_gain(0.0), 0.0) << tiny->name();
    EXPECT_TRUE(std::isfinite(10.0 * tiny->unit_gain(1e-300) * 1e-300)) << tiny->name();
  }
  // Widths are checked.
  EXPECT_THROW(make_unit_vector_delta(-0.1), InvalidArgument);
  EXPECT_THROW(make_saturation(0.0), InvalidArgument);
  EXPECT_THROW(make_tanh(NAN), InvalidArgument);
}

TEST(ReachingLaws, PsiMatchesEachDefinition) {
  const auto none = make_no_smoothing();
  const Eigen::Vector2d s(0.25, -4.0);
  Eigen::Vector2d psi;
  make_constant_rate_reaching(Eigen::Vector2d(2.0, 3.0))->psi(s, *none, psi);
  EXPECT_EQ(psi, Eigen::Vector2d(-2.0, 3.0));
  const auto expo = make_exponential_reaching(Eigen::Vector2d(2.0, 3.0), Eigen::Vector2d(1, 5));
  expo->psi(s, *none, psi);
  EXPECT_EQ(psi, Eigen::Vector2d(-2.0, 3.0));  // ψ is the sign part; −q s is Φ.
  EXPECT_EQ(expo->Phi(), Eigen::Matrix2d(Eigen::Vector2d(-1, -5).asDiagonal()));
  make_power_rate_reaching(Eigen::Vector2d(2.0, 3.0), 0.5)->psi(s, *none, psi);
  EXPECT_NEAR(psi(0), -2.0 * 0.5, 1e-15);
  EXPECT_NEAR(psi(1), 3.0 * 2.0, 1e-15);
  // Unit vector: ψ = −ρ P1 s / |P1 s| with P1 = diag(1/(2·1), 1/(2·4)) for Λ3* = diag(−1, −4).
  const auto uv = make_unit_vector_reaching(Eigen::Vector2d(-1.0, -4.0).asDiagonal(), 3.0);
  uv->psi(s, *none, psi);
  const Eigen::Vector2d v(0.5 * 0.25, 0.125 * -4.0);
  EXPECT_LT((psi - (-3.0 * v / v.norm())).norm(), 1e-15);
}

TEST(ReachingLaws, SuperTwistingIntegratesItsStateAtTheControlPeriod) {
  const auto none = make_no_smoothing();
  auto st = make_super_twisting_reaching(Eigen::VectorXd::Constant(1, 2.0),
                                         Eigen::VectorXd::Constant(1, 5.0));
  const Eigen::VectorXd s = Eigen::VectorXd::Constant(1, 4.0);
  Eigen::VectorXd psi(1);
  st->psi(s, *none, psi);
  EXPECT_DOUBLE_EQ(psi(0), -2.0 * 2.0);  // w = 0 at first.
  st->advance(s, *none, 0.1);
  st->advance(s, *none, 0.1);
  st->psi(s, *none, psi);
  EXPECT_NEAR(psi(0), -4.0 - 2 * 0.1 * 5.0, 1e-15);
  st->reset();
  st->psi(s, *none, psi);
  EXPECT_DOUBLE_EQ(psi(0), -4.0);
}

TEST(ReachingLaws, NonlinearTermOnTheErrorVanishesAtTheCommandedSteadyState) {
  // s = G (x − X_ss r): zero at x = X_ss r, so the holding error left by Eq. 21 disappears.
  // (rho = 1: near s = 0 the smoothed term is a gain rho/delta, and rho/delta = 20 drives the
  // saturated elevator into a limit cycle; docs/concepts.md, "Where the nonlinear term acts".)
  const std::string ex2 = "aircraft_longitudinal/examples/example2.toml";
  const SimulationResult on_state = test::fly(ex2, {"reaching.rho=1", "simulation.t_final=25"});
  const SimulationResult on_error =
      test::fly(ex2, {"reaching.rho=1", "reaching.nonlinear_on=error", "simulation.t_final=25"});
  ASSERT_TRUE(on_state.completed());
  ASSERT_TRUE(on_error.completed());
  EXPECT_GT(on_state.metrics.tracking[0].max_abs_final, 0.1);
  EXPECT_LT(on_error.metrics.tracking[0].max_abs_final, 1e-6);
}

// The ConfigError a configuration (example 2 with `overrides`) produces.
std::string config_error(const std::vector<std::string>& overrides,
                         const std::string& file = "aircraft_longitudinal/examples/example2.toml") {
  return test::message_of([&] { test::example_job(file, overrides); });
}

TEST(CompositionErrors, NameTheProblemAndTheFix) {
  EXPECT_THAT(config_error({"reaching.law=unit_vektor"}),
              HasSubstr("unknown reaching law 'unit_vektor' (did you mean 'unit_vector'?)"));
  EXPECT_THAT(config_error({"smoothing.kind=sat"}),
              HasSubstr("available: none, saturation, tanh, unit_vector_delta"));
  EXPECT_THAT(config_error({"reaching.lambda=[-3.0, 1.0]"}), HasSubstr("must be Hurwitz"));
  EXPECT_THAT(config_error({"smoothing.delta=-0.5"}), HasSubstr("smoothing.delta: must be >= 0"));
  EXPECT_THAT(config_error({"smoothing.kind=tanh", "smoothing.delta=0"}),
              HasSubstr("smoothing.delta: must be > 0 (the width)"));
  EXPECT_THAT(config_error({"simulation.dt=0"}), HasSubstr("simulation.dt: must be > 0"));
  EXPECT_THAT(config_error({"simulation.dt=-0.001"}), HasSubstr("simulation.dt: must be > 0"));
  EXPECT_THAT(config_error({"simulation.control_period=0.0001"}),
              HasSubstr("simulation.control_period: 0.0001 is smaller than dt = 0.001"));
  EXPECT_THAT(config_error({"reference.output=\"hh\""}),
              HasSubstr("no state named 'hh' (did you mean 'h'?)"));
  EXPECT_THAT(config_error({"simulation.initial_state.alfa=0.1"}),
              HasSubstr("no state named 'alfa' (did you mean 'alpha'?)"));
  EXPECT_THAT(config_error({"reference.kind=ramp"}), HasSubstr("unknown reference kind 'ramp'"));
  EXPECT_THAT(config_error({"simulation.integrator=euler"}),
              HasSubstr("unknown integrator 'euler'; available: dopri5, rk4"));
  EXPECT_THAT(config_error({"reaching.nonlinear_on=output"}), HasSubstr("must be \"state\""));
  EXPECT_THAT(config_error({"reaching.k=2.0"}), HasSubstr("unknown key 'k' in [reaching]"));
  EXPECT_THAT(config_error({"reference.times=[0.0, 1.0]"}),
              HasSubstr("unknown key 'times' in [reference]"));
  EXPECT_THAT(config_error({"controller.kind=fixd"}), HasSubstr("must be \"designed\""));
  EXPECT_THAT(config_error({"controller.rho=2.0"}), HasSubstr("unknown key 'rho' in [controller]"));
  EXPECT_THAT(config_error({"surface.designer=\"lqr\""},
                           "aircraft_longitudinal/examples/example2_printed.toml"),
              HasSubstr("does not apply to controller.kind = \"fixed\""));
  EXPECT_THAT(config_error({"controller.L=[[1.0, 2.0]]"},
                           "aircraft_longitudinal/examples/example2_printed.toml"),
              HasSubstr("controller.L: must be 2x8"));
}

}  // namespace composition_test
}  // namespace
}  // namespace smc
