// Closed-loop simulation benchmarks: paper example 2 (altitude ramp tracking of the aircraft)
// through the public simulation API, against the same arithmetic hand-written with fixed-size
// Eigen types. Quote BM_SimulateAircraftTracking / BM_Baseline_HandWrittenAircraftLoop from one
// run; the machines are shared and noisy.

#include <benchmark/benchmark.h>

#include <smc/core/design.h>
#include <smc/core/reaching_law.h>
#include <smc/core/sampled_controller.h>
#include <smc/core/simulation.h>
#include <smc/designers/lqr.h>
#include <smc/estimation/estimators.h>
#include <smc/linalg/c2d.h>
#include <smc/plugin_loader.h>
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "generic_aircraft.h"

namespace {

constexpr double kDt = 1e-3;
constexpr double kFinal = 15.0;
constexpr long long kSteps = 15000;  // kFinal / kDt.
constexpr double kRho = 10.0;
constexpr double kDelta = 0.5;
constexpr double kRampRate = 50.0;
constexpr double kHoldAfter = 4.0;
constexpr Eigen::Index kH = 4;  // Index of the altitude h in the state.

using Vector8 = Eigen::Matrix<double, 8, 1>;
using Matrix8 = Eigen::Matrix<double, 8, 8>;
using Matrix82 = Eigen::Matrix<double, 8, 2>;
using Matrix28 = Eigen::Matrix<double, 2, 8>;
using Matrix5 = Eigen::Matrix<double, 5, 5>;
using Matrix52 = Eigen::Matrix<double, 5, 2>;
using Vector5 = Eigen::Matrix<double, 5, 1>;
using Vector2 = Eigen::Vector2d;

// Columns of the hand-written log: t, x (8), u (2), s (2).
constexpr int kLogColumns = 13;
using Log = Eigen::Matrix<double, Eigen::Dynamic, kLogColumns, Eigen::RowMajor>;

// The loaded plant and the example-2 design, computed once.
struct Example2 {
  std::shared_ptr<smc::Plant> plant;
  smc::LinearModel model;
  smc::Design design;
  smc::SlidingModeGains gains;
  Eigen::MatrixXd lambda3_star;
  double elevator_min = 0.0;
  double elevator_max = 0.0;
};

const Example2& example2() {
  static const Example2 ex = [] {
    Example2 e;
    smc::PluginSearchPath path;
    path.folders = {SMC_PLUGIN_DIR};
    e.plant = smc::load_plant("aircraft_longitudinal", {}, path).plant;
    e.model = e.plant->linear_model();
    smc::DesignOptions options;
    e.lambda3_star = Eigen::Vector2d(-3.0, -3.0).asDiagonal();
    options.tracked_outputs = {"h"};
    const smc::LqrDesigner designer(Eigen::MatrixXd::Identity(8, 8));
    e.design = smc::design_controller(
        e.model, designer, *smc::make_unit_vector_reaching(e.lambda3_star, kRho), options);
    e.gains.L = e.design.L;
    e.gains.G = e.design.surface.G;
    e.gains.W = (e.gains.G * e.model.B).inverse();
    e.gains.F = e.design.feedforward->F;
    e.gains.X_ss = e.design.feedforward->x_ss;
    const smc::PlantInfo info = e.plant->info();
    e.elevator_min = info.input_min.at(0);
    e.elevator_max = info.input_max.at(0);
    return e;
  }();
  return ex;
}

std::unique_ptr<smc::Controller> make_controller(const Example2& e) {
  return smc::make_sliding_mode_controller(
      e.gains, smc::make_unit_vector_reaching(e.lambda3_star, kRho),
      smc::make_unit_vector_delta(kDelta), smc::NonlinearOn::kState);
}

std::vector<smc::TrackedReference> references() {
  return {{kH, std::shared_ptr<const smc::Reference>(
                   smc::make_ramp_hold_reference(kRampRate, kHoldAfter))}};
}

smc::SimulationOptions options() {
  smc::SimulationOptions o;
  o.integrator = "rk4";
  o.dt = kDt;
  o.t_final = kFinal;
  o.control_period = kDt;
  o.output_every = 1;
  return o;
}

// The hand-written loop: the plugin's truth model (airframe A_LO, B_LO fed the clamped elevator
// deflection, elevator actuator, engine lag), classic RK4 at dt with the input held, and the
// unit-vector law u = L x + F r + rho N x / (|M x| + delta), s = G x, sampled every step.
class HandWrittenLoop {
 public:
  explicit HandWrittenLoop(const Example2& e)
      : a_lo_(e.model.A.topLeftCorner<5, 5>()),
        // B_LO C_ACT with C_ACT = [I2 0]: its first two columns are B_LO.
        b_lo_(e.model.A.block<5, 2>(0, 5)),
        bandwidth_(e.model.B(5, 0)),
        engine_a_(e.model.A(7, 6), e.model.A(7, 7)),
        engine_b_(e.model.B(7, 1)),
        elevator_min_(e.elevator_min),
        elevator_max_(e.elevator_max),
        L_(e.design.L),
        M_(e.design.law.matrix("M")),
        N_(e.design.law.matrix("N")),
        G_(e.gains.G),
        F_(e.gains.F.col(0)) {}

  // Runs the whole example into `log` (kSteps + 1 rows, preallocated).
  void run(Log& log) const { run<true>(&log); }

  // Runs the whole example without a log: returns the one metric kept, the integral of the
  // squared altitude error (r - h)^2 over the run (trapezoid rule, in ft^2 s).
  double run_metrics_only() const { return run<false>(nullptr); }

 private:
  template <bool kLog>
  double run(Log* log) const {
    double ise = 0.0;
    Vector8 x = Vector8::Zero();
    Vector2 u = Vector2::Zero();
    Vector2 s = Vector2::Zero();
    Vector8 k1, k2, k3, k4, tmp;
    const double h = kDt;
    for (long long k = 0; k <= kSteps; ++k) {
      const double t = static_cast<double>(k) * kDt;
      const double r = kRampRate * std::clamp(t, 0.0, kHoldAfter);
      if constexpr (!kLog) {
        const double e = r - x(kH);
        ise += (k == 0 || k == kSteps ? 0.5 * kDt : kDt) * (e * e);
      }
      if (k < kSteps) {
        s.noalias() = G_ * x;
        const Vector2 mx = M_ * x;
        u.noalias() = L_ * x;
        u += F_ * r;
        u.noalias() += (kRho / (mx.norm() + kDelta)) * (N_ * x);
      }
      if constexpr (kLog) {
        auto row = log->row(k);
        row(0) = t;
        row.segment<8>(1) = x.transpose();
        row.segment<2>(9) = u.transpose();
        row.segment<2>(11) = s.transpose();
      }
      if (k == kSteps) break;
      derivatives(x, u, k1);
      tmp = x + (0.5 * h) * k1;
      derivatives(tmp, u, k2);
      tmp = x + (0.5 * h) * k2;
      derivatives(tmp, u, k3);
      tmp = x + h * k3;
      derivatives(tmp, u, k4);
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return ise;
  }

  void derivatives(const Vector8& x, const Vector2& u, Vector8& dx) const {
    const Vector5 airframe = x.head<5>();
    const double elevator = x(5);
    const Vector2 effectors(std::clamp(elevator, elevator_min_, elevator_max_), x(6));
    dx.head<5>() = a_lo_ * airframe + b_lo_ * effectors;
    dx(5) = bandwidth_ * (u(0) - elevator);
    dx(6) = x(7);
    dx(7) = engine_a_(0) * x(6) + engine_a_(1) * x(7) + engine_b_ * u(1);
  }

  Matrix5 a_lo_;
  Matrix52 b_lo_;
  double bandwidth_;
  Vector2 engine_a_;
  double engine_b_;
  double elevator_min_, elevator_max_;
  Matrix28 L_, M_, N_, G_;
  Vector2 F_;
};

// Runs both once and compares them. Cached.
struct Agreement {
  std::string error;  ///< Empty when they agree, otherwise why not.
  double max_dh = 0.0;
};

// The framework run on `plant` (the loaded plugin, or a plant with its derivatives) against the
// hand-written loop.
Agreement agree(const smc::Plant& plant) {
  try {
    const Example2& e = example2();
    const auto controller = make_controller(e);
    const smc::SimulationResult result = smc::simulate(plant, *controller, references(), options());
    if (!result.completed()) return {"the framework run did not complete: " + result.message};
    Log log(kSteps + 1, kLogColumns);
    HandWrittenLoop(e).run(log);
    const auto& data = result.trajectory.data;
    if (data.rows() != log.rows()) {
      return {"the framework logged " + std::to_string(data.rows()) + " rows, the baseline " +
              std::to_string(log.rows())};
    }
    // Framework columns: t, 8 states, 2 inputs, s1, s2, ref_h, 2 actual inputs.
    const double dh = (data.col(1 + kH) - log.col(1 + kH)).cwiseAbs().maxCoeff();
    const double dx = (data.middleCols(1, 8) - log.middleCols(1, 8)).cwiseAbs().maxCoeff();
    const double du = (data.middleCols(9, 2) - log.middleCols(9, 2)).cwiseAbs().maxCoeff();
    const double ds = (data.middleCols(11, 2) - log.middleCols(11, 2)).cwiseAbs().maxCoeff();
    if (!(dh < 1e-9) || !(dx < 1e-9) || !(du < 1e-9) || !(ds < 1e-9)) {
      std::ostringstream out;
      out << "framework and baseline disagree: max |dh| = " << dh << ", max |dx| = " << dx
          << ", max |du| = " << du << ", max |ds| = " << ds;
      return {out.str(), dh};
    }
    return {"", dh};
  } catch (const std::exception& ex) {
    return {std::string("setup failed: ") + ex.what()};
  }
}

const Agreement& agreement() {
  static const Agreement verdict = [] { return agree(*example2().plant); }();
  return verdict;
}

// The aircraft as a plant that does not step itself (generic_aircraft.h), made once.
const smc_bench::GenericAircraft& generic_aircraft() {
  static const smc_bench::GenericAircraft plant(example2().plant);
  return plant;
}

const Agreement& generic_agreement() {
  static const Agreement verdict = [] { return agree(generic_aircraft()); }();
  return verdict;
}

// False, with the benchmark skipped and the disagreement as its error, when the setup check
// failed: nothing is timed against a baseline that flies another run.
bool agreed(benchmark::State& state, const Agreement& check = agreement()) {
  if (check.error.empty()) return true;
  state.SkipWithError(check.error.c_str());
  return false;
}

// Paper example 2 through smc::simulate: RK4 at 1 ms for 15 s, ZOH every step, every step
// logged, metrics computed. The design is done once; simulate() resets the controller each run.
void BM_SimulateAircraftTracking(benchmark::State& state) {
  if (!agreed(state)) return;
  const Example2& e = example2();
  const std::vector<smc::TrackedReference> refs = references();
  const smc::SimulationOptions opt = options();
  const auto controller = make_controller(e);
  for (auto _ : state) {
    smc::SimulationResult result = smc::simulate(*e.plant, *controller, refs, opt);
    benchmark::DoNotOptimize(result.trajectory.data.data());
  }
  // The setup check: max |h_framework - h_hand_written| over the run, in ft.
  state.counters["max_abs_dh_ft"] = agreement().max_dh;
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(kSteps),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SimulateAircraftTracking)->Unit(benchmark::kMillisecond);

// The same run on a plant that does not step itself (generic_aircraft.h: the aircraft's
// derivatives without SMC_PLANT_RK4_STEP): the simulator's generic RK4, four calls through
// Plant::derivatives per step. Quote it against BM_Baseline_HandWrittenAircraftLoop.
void BM_SimulateAircraftGenericStep(benchmark::State& state) {
  if (!agreed(state, generic_agreement())) return;
  const Example2& e = example2();
  const std::vector<smc::TrackedReference> refs = references();
  const smc::SimulationOptions opt = options();
  const auto controller = make_controller(e);
  for (auto _ : state) {
    smc::SimulationResult result = smc::simulate(generic_aircraft(), *controller, refs, opt);
    benchmark::DoNotOptimize(result.trajectory.data.data());
  }
  state.counters["max_abs_dh_ft"] = generic_agreement().max_dh;
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(kSteps),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SimulateAircraftGenericStep)->Unit(benchmark::kMillisecond);

// The same run with the unit-vector law implicit on the sampled model (the secular-equation
// step, the disturbance prediction and Utkin's scaling into the elevator's limits), sampled at
// every step: what the implicit law costs beside BM_SimulateAircraftTracking's emulated one.
void BM_SimulateAircraftImplicit(benchmark::State& state) {
  const Example2& e = example2();
  const std::vector<smc::TrackedReference> refs = references();
  const smc::SimulationOptions opt = options();
  smc::SampledLawOptions o;
  o.u_min = Eigen::Vector2d(e.elevator_min, -std::numeric_limits<double>::infinity());
  o.u_max = Eigen::Vector2d(e.elevator_max, std::numeric_limits<double>::infinity());
  const auto controller =
      smc::make_sampled_controller(e.gains, smc::linalg::c2d(e.model.A, e.model.B, kDt),
                                   smc::make_unit_vector_reaching(e.lambda3_star, kRho),
                                   smc::make_no_smoothing(), smc::Discretization::kImplicit, o);
  double max_abs_s = 0.0;
  for (auto _ : state) {
    smc::SimulationResult result = smc::simulate(*e.plant, *controller, refs, opt);
    benchmark::DoNotOptimize(result.trajectory.data.data());
    max_abs_s = result.trajectory.data.col(11).cwiseAbs().tail(kSteps / 2).maxCoeff();
  }
  // The setup check: max |s1| over the second half of the run (the ramp holds from 4 s).
  state.counters["max_abs_s1_late"] = max_abs_s;
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(kSteps),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SimulateAircraftImplicit)->Unit(benchmark::kMillisecond);

// The same run on the estimate of a steady-state Kalman filter from u, q, theta and h (the
// output_feedback_aircraft.toml loop, noiseless here): what an estimator costs beside
// BM_SimulateAircraftTracking's full-state loop (the filter's 8x8 prediction and 8x4 correction
// at every step, and the estimate's log and metrics).
void BM_SimulateAircraftKalman(benchmark::State& state) {
  const Example2& e = example2();
  const std::vector<smc::TrackedReference> refs = references();
  smc::SimulationOptions opt = options();
  opt.measurement.C = Eigen::MatrixXd::Zero(4, 8);
  const int measured[] = {0, 2, 3, 4};  // u, q, theta, h.
  for (int i = 0; i < 4; ++i) opt.measurement.C(i, measured[i]) = 1.0;
  opt.measurement.names = {"u", "q", "theta", "h"};
  smc::EstimatorContext c;
  c.model = e.model;
  c.C = opt.measurement.C;
  c.output_names = opt.measurement.names;
  c.x_op = Eigen::VectorXd::Zero(8);
  c.u_op = Eigen::VectorXd::Zero(2);
  c.period = kDt;
  c.sensor_period = kDt;
  smc::ParameterSet p;
  p.set("process_std", Eigen::VectorXd(Eigen::Vector2d(0.01, 0.1)));
  p.set("measurement_std", Eigen::VectorXd(Eigen::Vector4d(0.1, 0.0005, 0.0005, 0.5)));
  const auto estimator = smc::find_component(smc::estimators(), "kalman", "estimator").build(p, c);
  const auto controller = make_controller(e);
  double rms_alpha = 0.0;
  for (auto _ : state) {
    smc::SimulationResult result =
        smc::simulate(*e.plant, *controller, refs, opt, {}, estimator.get());
    benchmark::DoNotOptimize(result.trajectory.data.data());
    rms_alpha = result.metrics.estimation[1].rms;
  }
  // The setup check: the estimate of the unmeasured angle of attack, rms error in rad.
  state.counters["rms_alpha_error"] = rms_alpha;
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(kSteps),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SimulateAircraftKalman)->Unit(benchmark::kMillisecond);

// Baseline: the same run hand-written with fixed-size Eigen types into a preallocated log.
void BM_Baseline_HandWrittenAircraftLoop(benchmark::State& state) {
  if (!agreed(state)) return;
  const HandWrittenLoop loop(example2());
  Log log(kSteps + 1, kLogColumns);
  for (auto _ : state) {
    loop.run(log);
    benchmark::DoNotOptimize(log.data());
    benchmark::ClobberMemory();
  }
  // The setup check: max |h_framework - h_hand_written| over the run, in ft.
  state.counters["max_abs_dh_ft"] = agreement().max_dh;
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(kSteps),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Baseline_HandWrittenAircraftLoop)->Unit(benchmark::kMillisecond);

// Baseline of a metrics-only flight (a Monte Carlo sample, a tuner's scenario): the same
// hand-written loop without the log, keeping one metric, the integral of the squared altitude
// error (one multiply-add per instant); no other metric (no state, input or sliding sums, no
// chatter FFT, no settling time). Its counter `samples_per_s_2cores` is 2 / its time: quote
// BM_MonteCarloAircraft's samples_per_s (bm_montecarlo.cc) against it from the same run.
void BM_Baseline_HandWrittenAircraftMetricsOnly(benchmark::State& state) {
  if (!agreed(state)) return;
  const HandWrittenLoop loop(example2());
  double ise = 0.0;
  for (auto _ : state) {
    ise = loop.run_metrics_only();
    benchmark::DoNotOptimize(ise);
  }
  state.counters["ise_h_ft2s"] = ise;
  state.counters["samples_per_s_2cores"] =
      benchmark::Counter(2.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Baseline_HandWrittenAircraftMetricsOnly)->Unit(benchmark::kMillisecond);

// The same loop flown `samples` times on two threads (half each, as BM_MonteCarloAircraft's 400
// samples on its two): the hand-written rate two cores of this machine reach together, sharing
// caches, memory and clock. Wall time.
void BM_Baseline_HandWrittenAircraftMetricsOnly2Threads(benchmark::State& state) {
  if (!agreed(state)) return;
  const HandWrittenLoop loop(example2());
  const long long samples = state.range(0);
  double ise[2] = {0.0, 0.0};
  for (auto _ : state) {
    const auto fly = [&](int half) {
      for (long long i = half; i < samples; i += 2) ise[half] = loop.run_metrics_only();
    };
    std::thread other(fly, 1);
    fly(0);
    other.join();
    benchmark::DoNotOptimize(ise);
  }
  if (ise[0] != ise[1]) state.SkipWithError("the two threads' flights differ");
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Baseline_HandWrittenAircraftMetricsOnly2Threads)
    ->Arg(400)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
