// The walcott_zak and sliding_mode estimators flown at the control period on plants integrated
// here (RK4 at T/20 with u held and the fault f(t) evaluated at each stage): fault
// reconstruction from the equivalent output injection, convergence of the state estimate, the
// implicit injection holding e_y = 0 exactly (no chattering), and the refusals.
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/estimator.h>
#include <smc/estimation/estimators.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "support/json_matrix.h"

namespace smc {
namespace {

const EstimatorComponent& member(const std::string& name) {
  return find_component(estimators(), name, "estimator");
}

struct Plant {
  Eigen::MatrixXd A, B, C;
  Eigen::VectorXcd sliding_poles;
};

// A corpus plant of observer_octave.json, with its C and sliding poles.
Plant corpus_plant(const std::string& name) {
  const nlohmann::json data = test::load_json("observer_octave.json");
  for (const nlohmann::json& j : data["cases"]) {
    if (j["name"] != name) continue;
    return {test::to_matrix(j["A"]), test::to_matrix(j["B"]), test::to_matrix(j["C"]),
            test::to_poles(j["sliding_poles"])};
  }
  ADD_FAILURE() << "no case " << name;
  return {};
}

EstimatorContext context_for(const Plant& plant, double T) {
  EstimatorContext c;
  c.model.A = plant.A;
  c.model.B = plant.B;
  for (Eigen::Index i = 0; i < plant.A.rows(); ++i) {
    c.model.state_names.push_back("x" + std::to_string(i + 1));
  }
  for (Eigen::Index i = 0; i < plant.B.cols(); ++i) {
    c.model.input_names.push_back("u" + std::to_string(i + 1));
  }
  c.C = plant.C;
  for (Eigen::Index i = 0; i < plant.C.rows(); ++i) {
    c.output_names.push_back("y" + std::to_string(i + 1));
  }
  c.x_op = Eigen::VectorXd::Zero(plant.A.rows());
  c.u_op = Eigen::VectorXd::Zero(plant.B.cols());
  c.period = T;
  c.sensor_period = T;
  c.noise_std = Eigen::VectorXd::Zero(plant.C.rows());
  return c;
}

ParameterSet parameters(const Plant& plant, double output_pole, double rho) {
  return parameter_set(
      {{"sliding_poles", plant.sliding_poles}, {"output_poles", output_pole}, {"rho", rho}});
}

// ẋ = A x + B (u + f(t)) over one period T, u held, by RK4 at h = T / 20: linear in x, u and
// the values of f it reads (at s, s + h/2 and s + h of each substep s), so one period is
// x⁺ = Φ x + Γ u + G [f(t + τ_0); ...; f(t + τ_59)], the matrices built once by stepping unit
// vectors (a flight of 20,000 periods then costs one product a period, not 80 evaluations).
class Truth {
 public:
  static constexpr int kSubsteps = 20;
  static constexpr int kTimes = 3 * kSubsteps;

  Truth(const Plant& p, double T) : p_(p), h_(T / kSubsteps) {
    const Eigen::Index n = p.A.rows(), m = p.B.cols();
    Phi_.resize(n, n);
    Gamma_.resize(n, m);
    G_.resize(n, kTimes * m);
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n), zero_u = Eigen::VectorXd::Zero(m);
    Eigen::VectorXd zero_f = Eigen::VectorXd::Zero(kTimes * m);
    for (Eigen::Index i = 0; i < n; ++i) {
      e.setZero();
      e(i) = 1.0;
      Phi_.col(i) = substeps(e, zero_u, zero_f);
    }
    e.setZero();
    for (Eigen::Index j = 0; j < m; ++j)
      Gamma_.col(j) = substeps(e, Eigen::VectorXd::Unit(m, j), zero_f);
    for (Eigen::Index j = 0; j < kTimes * m; ++j) {
      G_.col(j) = substeps(e, zero_u, Eigen::VectorXd::Unit(kTimes * m, j));
    }
    fv_.resize(kTimes * m);
  }

  // x over [t, t + T] with u held and the fault f.
  void advance(double t, const Eigen::VectorXd& u, const std::function<Eigen::VectorXd(double)>& f,
               Eigen::VectorXd& x) {
    const Eigen::Index m = p_.B.cols();
    for (int i = 0; i < kSubsteps; ++i) {
      const double s = t + i * h_;
      fv_.segment((3 * i) * m, m) = f(s);
      fv_.segment((3 * i + 1) * m, m) = f(s + h_ / 2);
      fv_.segment((3 * i + 2) * m, m) = f(s + h_);
    }
    x = Phi_ * x + Gamma_ * u + G_ * fv_;
  }

 private:
  // The RK4 substeps from x with u held and the fault values fv (kTimes blocks of m).
  Eigen::VectorXd substeps(Eigen::VectorXd x, const Eigen::VectorXd& u,
                           const Eigen::VectorXd& fv) const {
    const Eigen::Index m = p_.B.cols();
    auto rhs = [&](int i, int at, const Eigen::VectorXd& z) -> Eigen::VectorXd {
      return p_.A * z + p_.B * (u + fv.segment((3 * i + at) * m, m));
    };
    for (int i = 0; i < kSubsteps; ++i) {
      const Eigen::VectorXd k1 = rhs(i, 0, x);
      const Eigen::VectorXd k2 = rhs(i, 1, x + h_ / 2 * k1);
      const Eigen::VectorXd k3 = rhs(i, 1, x + h_ / 2 * k2);
      const Eigen::VectorXd k4 = rhs(i, 2, x + h_ * k3);
      x += h_ / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return x;
  }

  const Plant& p_;
  double h_;
  Eigen::MatrixXd Phi_, Gamma_, G_;
  Eigen::VectorXd fv_;
};

struct Flight {
  double fault_rms_error = 0.0, fault_rms = 0.0;  // Over t >= 1 s.
  double final_state_error = 0.0, final_state = 0.0;
  double max_output_error_late = 0.0;  // max |e_y| over the second half.
  Eigen::VectorXd x, x_hat;
};

// Flies `estimator` for `duration` against the plant from x0, x̂(0) = x_hat0 (zero when
// empty), with u(t) sines held over each period and the matched fault f(t).
Flight fly(const Plant& p, Estimator& estimator, double T, double duration,
           const Eigen::VectorXd& x0, const std::function<Eigen::VectorXd(double)>& f,
           const Eigen::VectorXd& x_hat0 = Eigen::VectorXd()) {
  const Eigen::Index n = p.A.rows(), m = p.B.cols();
  Eigen::VectorXd x = x0, x_hat(n),
                  signals(static_cast<Eigen::Index>(estimator.signal_names().size()));
  estimator.reset(x_hat0.size() == n ? x_hat0 : Eigen::VectorXd::Zero(n));
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m);
  Flight out;
  double err2 = 0.0, ref2 = 0.0;
  const int steps = static_cast<int>(std::lround(duration / T));
  Truth truth(p, T);
  for (int k = 1; k <= steps; ++k) {
    const double t = (k - 1) * T;
    truth.advance(t, u, f, x);
    const Eigen::VectorXd y = p.C * x;
    estimator.sample(y, true, u, T, x_hat, signals);
    const double tk = k * T;
    if (signals.size() > 0 && tk >= 1.0) {
      const Eigen::VectorXd fk = f(tk);
      err2 += (signals - fk).squaredNorm();
      ref2 += fk.squaredNorm();
    }
    if (k > steps / 2) {
      out.max_output_error_late =
          std::max(out.max_output_error_late, (p.C * x_hat - y).cwiseAbs().maxCoeff());
    }
    for (Eigen::Index i = 0; i < m; ++i) {
      u(i) = 0.3 * std::sin((0.7 + 0.4 * static_cast<double>(i)) * tk);  // The next input.
    }
  }
  out.fault_rms_error = std::sqrt(err2);
  out.fault_rms = std::sqrt(ref2);
  out.final_state_error = (x_hat - x).norm();
  out.final_state = x.norm();
  out.x = x;
  out.x_hat = x_hat;
  return out;
}

// The truth's one-period map is its RK4 substeps: against the substeps stepped directly, over a
// period with a time-varying fault on both inputs, from a random state.
TEST(SlidingModeEstimator, TheTruthMapIsItsRk4Substeps) {
  const Plant p = corpus_plant("l1011r");
  const double T = 1e-3, t = 0.37;
  const auto f = [](double s) { return Eigen::Vector2d(std::sin(40.0 * s), std::cos(25.0 * s)); };
  const Eigen::VectorXd u = Eigen::Vector2d(0.3, -0.2);
  Eigen::VectorXd direct = Eigen::VectorXd::LinSpaced(5, 0.5, -0.3);
  Eigen::VectorXd mapped = direct;
  const double h = T / Truth::kSubsteps;
  const auto rhs = [&](double s, const Eigen::VectorXd& z) -> Eigen::VectorXd {
    return p.A * z + p.B * (u + f(s));
  };
  for (int i = 0; i < Truth::kSubsteps; ++i) {
    const double s = t + i * h;
    const Eigen::VectorXd k1 = rhs(s, direct);
    const Eigen::VectorXd k2 = rhs(s + h / 2, direct + h / 2 * k1);
    const Eigen::VectorXd k3 = rhs(s + h / 2, direct + h / 2 * k2);
    const Eigen::VectorXd k4 = rhs(s + h, direct + h * k3);
    direct += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  Truth truth(p, T);
  truth.advance(t, u, f, mapped);
  EXPECT_LE((mapped - direct).cwiseAbs().maxCoeff(), 1e-14 * (1.0 + direct.cwiseAbs().maxCoeff()));
  EXPECT_GT((direct - Eigen::VectorXd::LinSpaced(5, 0.5, -0.3)).norm(), 1e-6);  // It moved.
}

// L-1011 (n = 5, m = 2, p = 4, no invariant zero): the matched fault f = sin t on the
// elevator (input 1) is read back from the equivalent output injection within 1% rms after
// 1 s, while the output error stays exactly on e_y = 0.
TEST(SlidingModeEstimator, ReconstructsAMatchedActuatorFault) {
  const Plant p = corpus_plant("l1011r");
  const double T = 1e-3;
  const EstimatorContext context = context_for(p, T);
  const std::unique_ptr<Estimator> est =
      member("sliding_mode").build(parameters(p, -5.0, 2.0), context);
  ASSERT_EQ(est->signal_names(), (std::vector<std::string>{"fault_u1", "fault_u2"}));
  const Eigen::VectorXd x0 = (Eigen::VectorXd(5) << 0.1, -0.2, 0.05, 0.1, -0.1).finished();
  const auto fault = [](double t) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(2);
    f(0) = std::sin(t);
    return f;
  };
  const Flight run = fly(p, *est, T, 10.0, x0, fault);
  const double ratio = run.fault_rms_error / run.fault_rms;
  std::cout << "[l1011r fault] rms(f^ - f) / rms f over t >= 1 s: " << ratio
            << ", max |e_y| over the second half " << run.max_output_error_late
            << ", |x^ - x| at 10 s " << run.final_state_error << "\n";
  EXPECT_LE(ratio, 0.01);
  EXPECT_LE(run.max_output_error_late, 1e-12);  // On the surface: no chattering at all.
}

// compped (n = 4, m = 1, p = 2, the invariant zero −2): a fault appearing at t = 0 on its
// single input, the estimator started at the true state. (From an initial error of 0.1 per
// state, the error along the zero's mode, which no gain moves, is still e^{−2} of it at 1 s
// and the rms over t >= 1 s is 1.8%; the l1011r test above starts from an error.)
TEST(SlidingModeEstimator, ReconstructsAFaultWithAnInvariantZero) {
  const Plant p = corpus_plant("compped");
  const double T = 1e-3;
  const std::unique_ptr<Estimator> est =
      member("sliding_mode").build(parameters(p, -5.0, 2.0), context_for(p, T));
  const auto fault = [](double t) { return Eigen::VectorXd::Constant(1, std::sin(t)); };
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(4, 0.1);
  const Flight run = fly(p, *est, T, 10.0, x0, fault, x0);
  const double ratio = run.fault_rms_error / run.fault_rms;
  std::cout << "[compped fault] rms(f^ - f) / rms f over t >= 1 s: " << ratio << "\n";
  EXPECT_LE(ratio, 0.01);
}

// Without fault the state error decays with the slowest of the zeros, sliding poles (−1.5)
// and output poles: after 20 s, |x̂ − x| ≤ 1e-8 (1 + |x|) for both observers.
TEST(SlidingModeEstimator, StateEstimateConvergesOnTheNoiselessPlant) {
  const auto none = [](double) { return Eigen::VectorXd::Zero(2); };
  for (const std::string name : {"sliding_mode", "walcott_zak"}) {
    for (const std::string plant_name : {"l1011r", "aircraft"}) {
      SCOPED_TRACE(name + " on " + plant_name);
      const Plant p = corpus_plant(plant_name);
      const double T = 1e-3;
      const std::unique_ptr<Estimator> est =
          member(name).build(parameters(p, -5.0, 1.0), context_for(p, T));
      const Eigen::VectorXd x0 = Eigen::VectorXd::LinSpaced(p.A.rows(), 0.2, -0.2);
      const Flight run = fly(p, *est, T, 20.0, x0, none);
      std::cout << "[" << name << " " << plant_name << "] |x^ - x| at 20 s "
                << run.final_state_error << " (|x| " << run.final_state << ")\n";
      EXPECT_LE(run.final_state_error, 1e-8 * (1.0 + run.final_state));
    }
  }
  // compped, single input, one zero.
  const Plant p = corpus_plant("compped");
  const auto none1 = [](double) { return Eigen::VectorXd::Zero(1); };
  for (const std::string name : {"sliding_mode", "walcott_zak"}) {
    const std::unique_ptr<Estimator> est =
        member(name).build(parameters(p, -5.0, 1.0), context_for(p, 1e-3));
    const Flight run = fly(p, *est, 1e-3, 20.0, Eigen::VectorXd::Constant(4, 0.1), none1);
    EXPECT_LE(run.final_state_error, 1e-8 * (1.0 + run.final_state)) << name;
  }
}

// The operating point: absolute states and outputs in, deviations inside.
TEST(SlidingModeEstimator, WorksInDeviationsFromTheOperatingPoint) {
  const Plant p = corpus_plant("compped");
  EstimatorContext context = context_for(p, 1e-3);
  context.x_op = (Eigen::VectorXd(4) << 1.0, -2.0, 0.5, 3.0).finished();
  context.u_op = Eigen::VectorXd::Constant(1, 0.7);
  const std::unique_ptr<Estimator> est =
      member("sliding_mode").build(parameters(p, -5.0, 1.0), context);
  // The plant at rest at the operating point (an equilibrium of the deviation model): the
  // estimate started there stays there and sees no fault.
  est->reset(context.x_op);
  Eigen::VectorXd x_hat(4), f(1);
  for (int k = 0; k < 100; ++k) est->sample(p.C * context.x_op, true, context.u_op, 1e-3, x_hat, f);
  EXPECT_LE((x_hat - context.x_op).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE(std::abs(f(0)), 1e-14);
}

std::string refusal(const std::function<void()>& build) {
  try {
    build();
  } catch (const Error& e) {
    return e.what();
  }
  return "no throw";
}

TEST(SlidingModeEstimator, RefusesWhatItCannotBuild) {
  // The double integrator measuring the position: C B = 0 (the family's example plant does not
  // qualify; with y = x this example builds).
  Plant di{(Eigen::MatrixXd(2, 2) << 0, 1, 0, 0).finished(),
           (Eigen::MatrixXd(2, 1) << 0, 1).finished(), (Eigen::MatrixXd(1, 2) << 1, 0).finished(),
           Eigen::VectorXcd()};
  for (const std::string name : {"sliding_mode", "walcott_zak"}) {
    SCOPED_TRACE(name);
    const EstimatorComponent& c = member(name);
    ASSERT_TRUE(c.info.example.has_value());
    std::string what = refusal([&] { c.build(*c.info.example, context_for(di, 1e-3)); });
    EXPECT_NE(what.find("rank(C B) = 0 < m = 1"), std::string::npos) << what;
    Plant full = di;
    full.C = Eigen::MatrixXd::Identity(2, 2);
    EXPECT_TRUE(c.build(*c.info.example, context_for(full, 1e-3)));
    // rho < 0, unstable output poles, a wrong number of sliding poles.
    what = refusal([&] { c.build(parameters(full, -5.0, -1.0), context_for(full, 1e-3)); });
    EXPECT_NE(what.find(name + ".rho: must be >= 0 and finite"), std::string::npos) << what;
    EXPECT_NE(what.find("got -1"), std::string::npos) << what;
    what = refusal([&] { c.build(parameters(full, 2.0, 1.0), context_for(full, 1e-3)); });
    EXPECT_NE(what.find(name + ".output_poles: entry 1 = 2 is not stable"), std::string::npos)
        << what;
    const Plant l = corpus_plant("l1011r");  // n − p − r = 5 − 4 − 0 = 1.
    Plant two = l;
    two.sliding_poles = Eigen::VectorXcd::Constant(2, {-1.0, 0.0});
    what = refusal([&] { c.build(parameters(two, -5.0, 1.0), context_for(two, 1e-3)); });
    EXPECT_NE(what.find(name + ".sliding_poles: 2 given, n - p - r = 5 - 4 - 0 = 1 needed"),
              std::string::npos)
        << what;
    // Unstable invariant zero: ż1 = z1 + y, ẏ = z1 − y + u.
    Plant nmp{(Eigen::MatrixXd(2, 2) << 1, 1, 1, -1).finished(),
              (Eigen::MatrixXd(2, 1) << 0, 1).finished(),
              (Eigen::MatrixXd(1, 2) << 0, 1).finished(), Eigen::VectorXcd()};
    what = refusal([&] { c.build(parameters(nmp, -5.0, 1.0), context_for(nmp, 1e-3)); });
    EXPECT_NE(what.find("invariant zero(s) 1 with Re >= 0"), std::string::npos) << what;
    // An unobservable unstable mode.
    Plant hidden{(Eigen::MatrixXd(2, 2) << 1, 0, 0, -2).finished(),
                 (Eigen::MatrixXd(2, 1) << 0, 1).finished(),
                 (Eigen::MatrixXd(1, 2) << 0, 1).finished(), Eigen::VectorXcd()};
    what = refusal([&] { c.build(parameters(hidden, -5.0, 1.0), context_for(hidden, 1e-3)); });
    EXPECT_NE(what.find("(A, C) is not detectable: mode(s) 1 of A"), std::string::npos) << what;
    // Sizes: C without n columns; no measurement.
    EstimatorContext bad = context_for(full, 1e-3);
    bad.C = Eigen::MatrixXd::Identity(2, 3);
    what = refusal([&] { c.build(*c.info.example, bad); });
    EXPECT_NE(what.find("C must have n = 2 columns, got 2x3"), std::string::npos) << what;
    bad.C.resize(0, 0);
    what = refusal([&] { c.build(*c.info.example, bad); });
    EXPECT_NE(what.find("needs a measurement"), std::string::npos) << what;
    // A period too long for the sampled reduced-order error.
    const Plant pendulum = corpus_plant("invpen");  // An unstable mode at 5.87 1/s.
    what = refusal([&] { c.build(parameters(pendulum, -5.0, 1.0), context_for(pendulum, 1.0)); });
    EXPECT_NE(what.find("spectral radius"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace smc
