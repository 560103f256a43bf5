// The paper's aircraft examples flown against the reference plugin: the printed gains against
// the independent reference simulation, finite-time reaching, smoothing, and the verdicts of
// example 3.

#include <gtest/gtest.h>

#include <smc/core/controller.h>
#include <smc/core/simulation.h>
#include <smc/core/smoothing.h>
#include <algorithm>
#include <cmath>

#include "sim_test_util.h"
#include "support/json_matrix.h"

namespace smc {
namespace {
namespace aircraft_cases_test {

constexpr const char* kAircraft = "aircraft_longitudinal/examples/";

std::string example(const std::string& name) {
  return std::string(kAircraft) + name + ".toml";
}

TEST(AircraftExample2, PrintedGainsReproduceTheReferenceSimulation) {
  // aircraft.json → reference_simulation, computed by two independent loops (Eigen, NumPy):
  // the printed example-2 gains, rho = 10, delta = 0.5, Eq. 21 on the measured state, elevator
  // deflection saturated at [-25, +15] deg, RK4 1 ms with ZOH, 15 s, error sampled every step.
  const nlohmann::json data = test::load_json("aircraft.json");
  const nlohmann::json& printed = data["paper_appendix"]["example2"];
  const nlohmann::json& reference = data["reference_simulation"];
  const LoadedPlant plant = load_plant("aircraft_longitudinal", {}, test::real_plugins());
  FixedGains g;
  g.L = test::to_matrix(printed["L"]);
  g.M = test::to_matrix(printed["M"]);
  g.N = test::to_matrix(printed["N"]);
  g.F = test::to_matrix(printed["F_F"]);
  g.rho = 10.0;
  auto controller = make_fixed_gain_controller(g, make_unit_vector_delta(0.5), NonlinearOn::kState);
  SimulationOptions o;
  o.t_final = 15.0;
  o.dt = 1e-3;
  const SimulationResult r =
      simulate(*plant.plant, *controller, {{4, make_ramp_hold_reference(50.0, 4.0)}}, o);
  ASSERT_TRUE(r.completed()) << r.message;
  const double altitude = reference["max_abs_altitude_error_ft"];
  const double speed = reference["max_abs_speed_deviation_ft_s"];
  EXPECT_NEAR(r.metrics.tracking.at(0).max_abs, altitude, 0.01 * altitude);
  EXPECT_NEAR(test::state_max(r, "u"), speed, 0.01 * speed);
  // The shipped fixed-gain example flies the same gains through the configuration layer.
  const SimulationResult shipped = test::fly(example("example2_printed"));
  EXPECT_NEAR(shipped.metrics.tracking.at(0).max_abs, r.metrics.tracking.at(0).max_abs, 1e-9);
}

TEST(AircraftExample2, DesignedUnitVectorLawIsThePapersFormula) {
  // Flown through the reaching-law and smoothing interfaces, every commanded input equals
  // u = L x + F_F h_c + rho N x / (|M x| + delta) with the design's own L, M, N, F_F.
  const compose::SimulationJob job = test::example_job(example("example2"));
  const SimulationResult r = compose::run_simulation(job);
  ASSERT_TRUE(r.completed());
  const Design& d = job.design->design;
  const auto& data = r.trajectory.data;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < data.rows(); i += 97) {
    const Eigen::VectorXd x = data.row(i).segment(1, 8).transpose();
    const Eigen::VectorXd u = data.row(i).segment(9, 2).transpose();
    const double hc = data(i, 13);
    const Eigen::VectorXd expected =
        d.L * x + d.feedforward->F * hc +
        10.0 * d.law.matrix("N") * x / ((d.law.matrix("M") * x).norm() + 0.5);
    worst = std::max(worst, (u - expected).cwiseAbs().maxCoeff() / (1.0 + expected.norm()));
  }
  EXPECT_LT(worst, 1e-12);
  // Our own design meets the paper's 50 ft.
  EXPECT_LT(r.metrics.tracking.at(0).max_abs, 50.0);
}

TEST(AircraftExample1, ReachesTheSlidingModeInFiniteTimeOnlyWithTheNonlinearTerm) {
  // Halving the reaching band ten times over costs an exponential approach ln(10)/|λ| each
  // time; a finite-time approach (discontinuous term) reaches all bands at nearly once.
  const auto reaching = [](const std::vector<std::string>& overrides, double fraction) {
    std::vector<std::string> all = overrides;
    all.push_back("metrics.reaching_tolerance=" + std::to_string(fraction));
    const SimulationResult r = test::fly(example("example1"), all);
    EXPECT_TRUE(r.completed());
    return r.metrics.reaching_time.value_or(INFINITY);
  };
  const double nl_coarse = reaching({"smoothing.delta=0"}, 1e-2);
  const double nl_fine = reaching({"smoothing.delta=0"}, 1e-3);
  const double lin_coarse = reaching({"reaching.rho=0"}, 1e-2);
  const double lin_fine = reaching({"reaching.rho=0"}, 1e-3);
  ASSERT_TRUE(std::isfinite(nl_fine));
  EXPECT_LT(nl_fine - nl_coarse, 0.2);
  // Λ3* = diag(-1, -0.5): the slow channel needs ln(10)/0.5 = 4.6 s more (or beyond the run).
  EXPECT_GT(lin_fine - lin_coarse, 2.0);
  EXPECT_LT(nl_coarse, lin_coarse);
}

TEST(AircraftExample1, SmoothingLowersEveryChatterMetric) {
  const SimulationResult sharp = test::fly(example("example1"), {"smoothing.delta=0"});
  ASSERT_TRUE(sharp.completed());
  // Every smoothing of the registry that has a width, at the same width.
  std::size_t widths = 0;
  for (const SmoothingComponent& smoothing : smoothings()) {
    const std::vector<ParameterSpec>& specs = smoothing.info.parameters;
    if (std::none_of(specs.begin(), specs.end(),
                     [](const ParameterSpec& p) { return p.name == "delta"; })) {
      continue;  // "none": the exact primitives.
    }
    ++widths;
    const std::string kind = smoothing.info.name;
    const SimulationResult smooth =
        test::fly(example("example1"), {"smoothing.kind=" + kind, "smoothing.delta=0.5"});
    ASSERT_TRUE(smooth.completed()) << kind;
    for (std::size_t j = 0; j < sharp.metrics.inputs.size(); ++j) {
      const auto& a = sharp.metrics.inputs[j];
      const auto& b = smooth.metrics.inputs[j];
      EXPECT_LT(b.total_variation_rate, a.total_variation_rate) << kind << " " << a.name;
      EXPECT_LT(b.high_frequency_fraction, a.high_frequency_fraction) << kind << " " << a.name;
    }
    for (std::size_t i = 0; i < sharp.metrics.sliding.size(); ++i) {
      EXPECT_LT(smooth.metrics.sliding[i].sign_switch_rate,
                sharp.metrics.sliding[i].sign_switch_rate)
          << kind << " s" << i + 1;
    }
  }
  EXPECT_GE(widths, 3u);
  // The discontinuous law really chatters: hundreds of sign switches per second.
  EXPECT_GT(sharp.metrics.sliding.at(0).sign_switch_rate, 100.0);
}

// Settled: the error left over the final 20% of the run is within 5% of the 200 ft climb.
bool settles(const SimulationResult& r) {
  return r.completed() && r.metrics.tracking.at(0).max_abs_final <= 10.0;
}

TEST(AircraftExample3, LossOfControlEffectivenessVerdicts) {
  const SimulationResult quarter = test::fly(example("example3_dB"));
  const SimulationResult half = test::fly(example("example3_dB"), {"plant.truth.dB_LO=-0.5"});
  EXPECT_TRUE(settles(quarter)) << quarter.metrics.tracking.at(0).max_abs_final;
  EXPECT_FALSE(settles(half)) << half.metrics.tracking.at(0).max_abs_final;
  EXPECT_GT(half.metrics.inputs.at(0).saturation_fraction, 0.5);
}

TEST(AircraftExample3, SlowerElevatorActuatorVerdicts) {
  const SimulationResult nominal =
      test::fly(example("example3_actuator"), {"plant.truth.elevator_bandwidth=20"});
  const SimulationResult half = test::fly(example("example3_actuator"));
  const SimulationResult quarter =
      test::fly(example("example3_actuator"), {"plant.truth.elevator_bandwidth=5"});
  ASSERT_TRUE(settles(nominal));
  EXPECT_TRUE(settles(half));
  EXPECT_LE(half.metrics.tracking.at(0).max_abs, 1.1 * nominal.metrics.tracking.at(0).max_abs);
  EXPECT_FALSE(settles(quarter));
  EXPECT_GT(quarter.metrics.inputs.at(0).saturation_fraction, 0.5);
}

}  // namespace aircraft_cases_test
}  // namespace
}  // namespace smc
