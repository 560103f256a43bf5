// The chatter metrics measure chatter: a smooth boundary-layer run has no sign switches and a
// small high-frequency share over its sliding phase, an exact (delta = 0) run reports its
// switching frequency. On the double integrator and on the paper's aircraft, every figure is
// recounted here from the logged trajectory (s and u at every control instant). The tracking
// metrics overshoot and settling_time are recomputed from the logged output and command.

#include <gtest/gtest.h>

#include <smc/core/metrics.h>
#include <smc/core/simulation.h>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "sim_test_util.h"

namespace smc {
namespace {
namespace chatter_metrics_test {

// ẍ = u, x1 tracking a unit step: the LQR surface, the unit-vector law with boundary layer
// delta (0: the exact discontinuous law).
std::string double_integrator(double delta, double t_final = 10.0) {
  return R"(
[plant]
plugin = "linear"
[plant.params]
A = [[0.0, 1.0], [0.0, 0.0]]
B = [[0.0], [1.0]]
[surface]
designer = "lqr"
Q = "identity"
[reaching]
law = "unit_vector"
lambda = [-2.0]
rho = 1.0
[smoothing]
kind = "unit_vector_delta"
delta = )" +
         std::to_string(delta) +
         R"(
[reference]
output = "x1"
kind = "step"
value = 1.0
[simulation]
dt = 0.001
t_final = )" +
         std::to_string(t_final) + "\n";
}

// A logged run, column by column: every row is an instant t_k = k dt; with the controller
// sampled every step the control samples are the rows 0..N−1 (the last row repeats the last
// input).
struct Logged {
  std::vector<double> t;
  std::vector<std::vector<double>> u, s;  // [input][sample], [sliding variable][sample].

  Logged(const SimulationResult& r, const std::vector<std::string>& inputs) {
    const auto& cols = r.trajectory.columns;
    const auto column = [&](const std::string& name) {
      const auto at = std::find(cols.begin(), cols.end(), name);
      EXPECT_NE(at, cols.end()) << name;
      const Eigen::Index j = at - cols.begin();
      std::vector<double> v;
      for (Eigen::Index k = 0; k + 1 < r.trajectory.data.rows(); ++k) {
        v.push_back(r.trajectory.data(k, j));
      }
      return v;
    };
    t = column("t");
    for (const std::string& name : inputs) u.push_back(column(name));
    for (std::size_t i = 0; i < inputs.size(); ++i)
      s.push_back(column("s" + std::to_string(i + 1)));
  }
  std::size_t size() const { return t.size(); }
};

// What the metrics must be, counted here from the log with the definitions of the manual.
struct Recount {
  double max_norm = 0.0;
  std::optional<std::size_t> reached;  // The first sample from which ‖s‖ ≤ ε holds.
  std::size_t from = 0;                // The first sample of the chatter window.
  double band = 0.0;
  std::vector<long long> switches;  // Per sliding variable, in the window.
  std::vector<double> variation;    // Per input, Σ|Δu| in the window.
};

Recount recount(const Logged& log, double T, double tolerance, double relative_band,
                double final_window) {
  Recount c;
  const std::size_t n = log.size();
  std::vector<double> norm(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    double sq = 0.0;
    for (const auto& si : log.s) sq += si[k] * si[k];
    norm[k] = std::sqrt(sq);
    c.max_norm = std::max(c.max_norm, norm[k]);
  }
  // Scan back from the end while ‖s‖ stays within ε.
  const double eps = tolerance * c.max_norm;
  std::size_t k = n;
  while (k > 0 && norm[k - 1] <= eps) --k;
  if (k < n) c.reached = k;
  if (c.reached) {
    c.from = *c.reached;
  } else {
    c.from = 0;
    while (c.from < n && log.t[c.from] < (1.0 - final_window) * T - 1e-12) ++c.from;
  }
  c.band = relative_band * c.max_norm;
  // Switches: the signs of the samples outside the band, and the changes between neighbours
  // of that list.
  for (const auto& si : log.s) {
    std::vector<int> signs;
    for (std::size_t j = c.from; j < n; ++j) {
      if (si[j] > c.band) signs.push_back(1);
      if (si[j] < -c.band) signs.push_back(-1);
    }
    long long changes = 0;
    for (std::size_t j = 1; j < signs.size(); ++j) changes += signs[j] != signs[j - 1] ? 1 : 0;
    c.switches.push_back(changes);
  }
  for (const auto& uj : log.u) {
    double sum = 0.0;
    for (std::size_t j = c.from + 1; j < n; ++j) sum += std::abs(uj[j] - uj[j - 1]);
    c.variation.push_back(sum);
  }
  return c;
}

struct Flown {
  SimulationResult result;
  Recount count;
  double window_seconds = 0.0;
  std::vector<std::vector<double>> window_u;  // Each input's samples in the window.
  std::vector<double> peak_u;                 // Each input's max |u| over the run.
  double switch_band = 0.0;                   // The relative band and floor.
};

Flown fly(const compose::SimulationJob& job, const std::vector<std::string>& inputs) {
  Flown f;
  f.result = compose::run_simulation(job);
  EXPECT_TRUE(f.result.completed()) << f.result.message;
  const Logged log(f.result, inputs);
  const double T = f.result.t_end;
  EXPECT_EQ(log.size(), static_cast<std::size_t>(std::llround(T / job.options.dt)));
  f.count = recount(log, T, job.metrics.reaching_tolerance, job.metrics.switch_band,
                    job.metrics.final_window);
  f.window_seconds = T - log.t[f.count.from];
  for (const auto& uj : log.u) {
    f.window_u.emplace_back(uj.begin() + f.count.from, uj.end());
    double peak = 0.0;
    for (double v : uj) peak = std::max(peak, std::abs(v));
    f.peak_u.push_back(peak);
  }
  f.switch_band = job.metrics.switch_band;
  return f;
}

// Every chatter metric of the run equals the recount.
void expect_recounted(const Flown& f) {
  const Metrics& m = f.result.metrics;
  const Recount& c = f.count;
  ASSERT_EQ(m.reaching_time.has_value(), c.reached.has_value());
  if (c.reached) {
    EXPECT_DOUBLE_EQ(*m.reaching_time, static_cast<double>(*c.reached) * 1e-3);
  }
  EXPECT_NEAR(m.chatter_window_start, static_cast<double>(c.from) * 1e-3, 1e-12);
  EXPECT_DOUBLE_EQ(m.switch_band, c.band);
  for (std::size_t i = 0; i < m.sliding.size(); ++i) {
    EXPECT_NEAR(m.sliding[i].sign_switch_rate,
                static_cast<double>(c.switches[i]) / f.window_seconds, 1e-9)
        << m.sliding[i].name;
  }
  for (std::size_t j = 0; j < m.inputs.size(); ++j) {
    EXPECT_NEAR(m.inputs[j].total_variation_rate, c.variation[j] / f.window_seconds,
                1e-9 * (1.0 + c.variation[j]))
        << m.inputs[j].name;
    // The spectrum itself is checked against a direct transform (chatter_spectrum_test); here,
    // that it is taken over the window's samples, and is 0 where u is still to rounding.
    const Eigen::Map<const Eigen::VectorXd> window(f.window_u[j].data(),
                                                   static_cast<Eigen::Index>(f.window_u[j].size()));
    const bool still = window.maxCoeff() - window.minCoeff() <= f.switch_band * f.peak_u[j];
    EXPECT_NEAR(m.inputs[j].high_frequency_fraction,
                still ? 0.0 : high_frequency_fraction(window, 1e-3, m.chatter_cutoff_hz), 1e-12)
        << m.inputs[j].name;
  }
}

TEST(ChatterMetrics, DoubleIntegratorSmoothRunHasNoSwitchesAndLittleHighFrequencyPower) {
  const Flown f = fly(test::job_from_text(double_integrator(0.05)), {"u1"});
  expect_recounted(f);
  ASSERT_TRUE(f.count.reached.has_value());
  EXPECT_EQ(f.count.switches.at(0), 0);
  EXPECT_EQ(f.result.metrics.sliding.at(0).sign_switch_rate, 0.0);
  EXPECT_LT(f.result.metrics.inputs.at(0).high_frequency_fraction, 0.02);
}

TEST(ChatterMetrics, DoubleIntegratorExactRunReportsItsSwitchingFrequency) {
  const Flown f = fly(test::job_from_text(double_integrator(0.0)), {"u1"});
  expect_recounted(f);
  ASSERT_TRUE(f.count.reached.has_value());
  // The discrete sign law: s changes sign at nearly every control instant (1000 per second);
  // u jumps by 2 rho each time.
  const double rate = f.result.metrics.sliding.at(0).sign_switch_rate;
  EXPECT_GT(rate, 900.0);
  EXPECT_LE(rate, 1000.0);
  EXPECT_GT(f.result.metrics.inputs.at(0).total_variation_rate, 0.9 * 2.0 * rate);
  EXPECT_GT(f.result.metrics.inputs.at(0).high_frequency_fraction, 0.9);
}

TEST(ChatterMetrics, RoundingNoiseCrossesZeroButNotTheBand) {
  // Left to converge for 40 s the smooth run's s is rounding noise about zero: it changes sign,
  // and the band does not count it.
  compose::SimulationJob job = test::job_from_text(double_integrator(0.05, 40.0));
  job.metrics.switch_band = 0.0;
  const Flown zero = fly(job, {"u1"});
  expect_recounted(zero);
  EXPECT_GT(zero.count.switches.at(0), 10);
  job.metrics.switch_band = MetricOptions{}.switch_band;
  const Flown banded = fly(job, {"u1"});
  expect_recounted(banded);
  EXPECT_EQ(banded.count.switches.at(0), 0);
  // Those crossings are of s below 1e-12 of its peak: far inside the default band.
  EXPECT_LT(1e-12, MetricOptions{}.switch_band);
}

TEST(ChatterMetrics, TheWholeRunFiguresKeepTheReachingPhase) {
  compose::SimulationJob job = test::job_from_text(double_integrator(0.05));
  const Flown f = fly(job, {"u1"});
  const Metrics& m = f.result.metrics;
  const Logged log(f.result, {"u1"});
  double variation = 0.0;
  for (std::size_t k = 1; k < log.size(); ++k) variation += std::abs(log.u[0][k] - log.u[0][k - 1]);
  EXPECT_NEAR(m.inputs[0].total_variation_rate_run, variation / f.result.t_end, 1e-12);
  const Eigen::Map<const Eigen::VectorXd> all(log.u[0].data(),
                                              static_cast<Eigen::Index>(log.size()));
  ASSERT_TRUE(m.inputs[0].high_frequency_fraction_run.has_value());  // A configured run's.
  EXPECT_NEAR(*m.inputs[0].high_frequency_fraction_run,
              high_frequency_fraction(all, 1e-3, m.chatter_cutoff_hz), 1e-12);
  // Without spectral_run (the API's default, a study that does not read it) the second FFT is
  // not taken, and the share is undefined rather than 0.
  job.metrics.spectral_run = false;
  const SimulationResult without = compose::run_simulation(job);
  EXPECT_FALSE(without.metrics.inputs[0].high_frequency_fraction_run.has_value());
  EXPECT_EQ(without.metrics.inputs[0].high_frequency_fraction, m.inputs[0].high_frequency_fraction);
  EXPECT_FALSE(MetricOptions{}.spectral_run);
  // The step transient is most of the run's variation: the sliding phase has little of it.
  EXPECT_LT(m.inputs[0].total_variation_rate, 0.5 * m.inputs[0].total_variation_rate_run);
}

constexpr const char* kExample1 = "aircraft_longitudinal/examples/example1.toml";

TEST(ChatterMetrics, AircraftSmoothRunHasNoSwitchesAndLittleHighFrequencyPower) {
  const Flown f = fly(test::example_job(kExample1), {"dE_cmd", "dTH_cmd"});
  expect_recounted(f);
  ASSERT_TRUE(f.count.reached.has_value());
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(f.count.switches[i], 0) << i;
    EXPECT_EQ(f.result.metrics.sliding[i].sign_switch_rate, 0.0) << i;
    EXPECT_LT(f.result.metrics.inputs[i].high_frequency_fraction, 0.05) << i;
  }
}

TEST(ChatterMetrics, AircraftExactRunReportsItsSwitchingFrequency) {
  const Flown f = fly(test::example_job(kExample1, {"smoothing.delta=0"}), {"dE_cmd", "dTH_cmd"});
  expect_recounted(f);
  ASSERT_TRUE(f.count.reached.has_value());
  // The unit-vector law switches at nearly every 1 ms control instant in both channels (s1 at
  // an amplitude of some 2e-7, driven through the unit vector by s2's chatter).
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GT(f.result.metrics.sliding[i].sign_switch_rate, 800.0) << i;
    EXPECT_LE(f.result.metrics.sliding[i].sign_switch_rate, 1000.0) << i;
  }
  // The throttle channel carries the chatter: most of its power is above the cutoff.
  EXPECT_GT(f.result.metrics.inputs.at(1).high_frequency_fraction, 0.5);
}

TEST(ChatterMetrics, AnInputStillToRoundingHasNoHighFrequencyShare) {
  // Example 2 flown for 60 s: s never stays within 1% of its peak (Eq. 21 leaves an offset),
  // so the window is the final one, t >= 48 s, where the inputs have long converged and move
  // only by rounding. The spectrum of that noise is mostly high-frequency; it is not chatter.
  const Flown f = fly(
      test::example_job("aircraft_longitudinal/examples/example2.toml", {"simulation.t_final=60"}),
      {"dE_cmd", "dTH_cmd"});
  expect_recounted(f);
  ASSERT_FALSE(f.count.reached.has_value());
  EXPECT_DOUBLE_EQ(f.result.metrics.chatter_window_start, 48.0);
  const auto& elevator = f.window_u.at(0);
  const Eigen::Map<const Eigen::VectorXd> window(elevator.data(),
                                                 static_cast<Eigen::Index>(elevator.size()));
  EXPECT_LE(window.maxCoeff() - window.minCoeff(), 1e-12 * f.peak_u[0]);
  EXPECT_GT(high_frequency_fraction(window, 1e-3, 10.0), 0.5);
  EXPECT_EQ(f.result.metrics.inputs.at(0).high_frequency_fraction, 0.0);
  // Over the whole run the same input moved: its share there is measured.
  EXPECT_GT(f.result.metrics.inputs.at(0).high_frequency_fraction_run.value(), 0.0);
}

// The tracking metrics from the log: the output y = x(state) and the command r at every
// instant, k = 0..N.
struct Tracked {
  std::vector<double> t, y, r;
};

Tracked tracked(const SimulationResult& r, const std::string& output) {
  const auto& cols = r.trajectory.columns;
  const auto index = [&](const std::string& name) {
    return std::find(cols.begin(), cols.end(), name) - cols.begin();
  };
  Tracked out;
  for (Eigen::Index k = 0; k < r.trajectory.data.rows(); ++k) {
    out.t.push_back(r.trajectory.data(k, 0));
    out.y.push_back(r.trajectory.data(k, index(output)));
    out.r.push_back(r.trajectory.data(k, index("ref_" + output)));
  }
  return out;
}

void expect_tracking_recounted(const SimulationResult& r, const std::string& output,
                               double error_band) {
  ASSERT_TRUE(r.completed());
  const Tracked log = tracked(r, output);
  const ErrorMetrics& e = r.metrics.tracking.at(0);
  // Overshoot: past the held (last) command, in the direction of travel from y(0).
  const double held = log.r.back();
  const double travel = held - log.y.front();
  double past = 0.0;
  for (double y : log.y) past = std::max(past, (travel > 0 ? 1.0 : -1.0) * (y - held));
  ASSERT_TRUE(e.overshoot.has_value());
  EXPECT_NEAR(*e.overshoot, past / std::abs(travel), 1e-12);
  // Settling time: after the last instant outside the band of the settled verdict.
  double peak_r = 0.0, peak_e = 0.0;
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    peak_r = std::max(peak_r, std::abs(log.r[k]));
    peak_e = std::max(peak_e, std::abs(log.y[k] - log.r[k]));
  }
  const double band = error_band * std::max(peak_r, peak_e);
  std::size_t first_inside = log.t.size();
  while (first_inside > 0 && std::abs(log.y[first_inside - 1] - log.r[first_inside - 1]) <= band) {
    --first_inside;
  }
  ASSERT_LT(first_inside, log.t.size());
  ASSERT_TRUE(e.settling_time.has_value());
  EXPECT_DOUBLE_EQ(*e.settling_time, log.t[first_inside]);
  // The identity with the settled verdict: the error is within its band over the final window
  // exactly when it settled before the window starts.
  EXPECT_EQ(e.max_abs_final <= band, *e.settling_time <= r.metrics.final_window_start);
}

TEST(TrackingMetrics, OvershootAndSettlingTimeOfADelayedStepOnTheDoubleIntegrator) {
  // A step from 0.2 to 1 at t = 1 s, from x1 = 0.2 moving up at 6: the output has 0.8 to
  // travel, and it runs past 1 before the step even comes.
  const compose::SimulationJob job = test::job_from_text(R"(
[plant]
plugin = "linear"
[plant.params]
A = [[0.0, 1.0], [0.0, 0.0]]
B = [[0.0], [1.0]]
[surface]
designer = "lqr"
Q = "identity"
[reaching]
law = "unit_vector"
lambda = [-2.0]
rho = 3.0
[smoothing]
kind = "none"
[reference]
output = "x1"
kind = "step"
value = 1.0
start = 1.0
initial = 0.2
[simulation]
dt = 0.001
t_final = 10.0
[simulation.initial_state]
x1 = 0.2
x2 = 6.0
)");
  const SimulationResult r = compose::run_simulation(job);
  expect_tracking_recounted(r, "x1", 0.02);
  EXPECT_GT(*r.metrics.tracking.at(0).overshoot, 0.0);
  EXPECT_GT(*r.metrics.tracking.at(0).settling_time, 1.0);  // Not before the step.
}

TEST(TrackingMetrics, OvershootAndSettlingTimeOfTheAircraftRampHold) {
  const SimulationResult r = test::fly("aircraft_longitudinal/examples/example2.toml");
  expect_tracking_recounted(r, "h", 0.02);
  // With a wider band the settling time can only come earlier.
  const SimulationResult wide =
      test::fly("aircraft_longitudinal/examples/example2.toml", {"settling.error_band=0.05"});
  expect_tracking_recounted(wide, "h", 0.05);
  EXPECT_LE(*wide.metrics.tracking.at(0).settling_time, *r.metrics.tracking.at(0).settling_time);
}

TEST(TrackingMetrics, AMovingCommandHasNoOvershootAndAStoppedRunNeither) {
  const compose::SimulationJob sine = test::job_from_text(R"(
[plant]
plugin = "linear"
[plant.params]
A = [[0.0, 1.0], [0.0, 0.0]]
B = [[0.0], [1.0]]
[surface]
designer = "lqr"
[reaching]
law = "unit_vector"
lambda = [-2.0]
rho = 1.0
[smoothing]
kind = "unit_vector_delta"
delta = 0.05
[reference]
output = "x1"
kind = "sine"
amplitude = 1.0
frequency_hz = 0.5
[simulation]
dt = 0.001
t_final = 4.0
)");
  const SimulationResult moving = compose::run_simulation(sine);
  ASSERT_TRUE(moving.completed());
  EXPECT_FALSE(moving.metrics.tracking.at(0).overshoot.has_value());
  compose::SimulationJob tight = test::job_from_text(double_integrator(0.05));
  tight.options.divergence_limit = 0.5;  // x1 climbs to 1: the run stops.
  const SimulationResult stopped = compose::run_simulation(tight);
  ASSERT_FALSE(stopped.completed());
  EXPECT_FALSE(stopped.metrics.tracking.at(0).overshoot.has_value());
  EXPECT_FALSE(stopped.metrics.tracking.at(0).settling_time.has_value());
}

}  // namespace chatter_metrics_test
}  // namespace
}  // namespace smc
