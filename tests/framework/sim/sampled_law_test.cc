// Laws on the sampled model against closed forms: Gao's steady 2-cycle, the implicit relay's
// exact cancellation of a constant disturbance, the implicit steps' own inclusions, the
// delay's prediction and Utkin's scaling into the limits.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/reaching_law.h>
#include <smc/core/sampled_controller.h>
#include <smc/core/simulation.h>
#include <smc/core/smoothing.h>
#include <smc/linalg/c2d.h>
#include <smc/linalg/lyap.h>
#include <cmath>
#include <random>

#include "../../support/expect.h"
#include "support/reference.h"
#include "test_plants.h"

namespace smc {
namespace {
namespace sampled_law_test {

using test::LinearTestPlant;
using ::testing::HasSubstr;

// Gains of the surface G for a loop without a command: only G is flown (and L for U_ss).
SlidingModeGains gains_of(const Eigen::MatrixXd& G, const Eigen::MatrixXd& B) {
  SlidingModeGains g;
  g.G = G;
  g.W = test::ref::inverse(Eigen::MatrixXd(G * B));
  g.L = Eigen::MatrixXd::Zero(G.rows(), G.cols());
  g.F = Eigen::MatrixXd::Zero(G.rows(), 0);
  g.X_ss = Eigen::MatrixXd::Zero(G.cols(), 0);
  return g;
}

// The loop closed on the nominal sampled model itself, x[k+1] = Φ x + Γ u: s per sample.
Eigen::MatrixXd fly_sampled(Controller& c, const linalg::SampledModel& model, Eigen::VectorXd x,
                            int samples) {
  const Eigen::Index m = c.num_inputs();
  Eigen::MatrixXd s(m, samples);
  Eigen::VectorXd u(m), sk(m);
  const Eigen::VectorXd r(0);
  c.reset();
  for (int k = 0; k < samples; ++k) {
    c.sample(x, r, model.T, u, sk);
    s.col(k) = sk;
    x = (model.Phi * x + model.Gamma * u).eval();
  }
  return s;
}

// Gao, Wang & Homaifa 1995: s[k+1] = (1 − qT) s − εT sgn s settles on the 2-cycle ±εT/(2 − qT)
// (the fixed point of two steps, (1 − qT)² s + qT εT), per channel, whatever the plant.
TEST(GaoLaw, SettlesOnTheTwoCycleOfClosedFormAmplitude) {
  struct Plant {
    Eigen::MatrixXd A, B, G;
    Eigen::VectorXd x0, eps, q;
  };
  std::vector<Plant> plants;
  plants.push_back({(Eigen::MatrixXd(2, 2) << 0, 1, -2, -0.5).finished(), Eigen::Vector2d(0, 1),
                    (Eigen::MatrixXd(1, 2) << 3, 1).finished(), Eigen::Vector2d(1, 0),
                    Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Constant(1, 40)});
  // Two coupled axes, x = [p1, p2, v1, v2], with s_i = c_i p_i + v_i: stable zero dynamics.
  const Eigen::MatrixXd A =
      (Eigen::MatrixXd(4, 4) << 0, 0, 1, 0, 0, 0, 0, 1, -1, 0.5, -0.2, 0.1, 0.3, -2, 0, -0.4)
          .finished();
  const Eigen::MatrixXd B = (Eigen::MatrixXd(4, 2) << 0, 0, 0, 0, 1, 0.3, 0.2, 1).finished();
  const Eigen::MatrixXd G = (Eigen::MatrixXd(2, 4) << 2, 0, 1, 0, 0, 5, 0, 1).finished();
  plants.push_back({A, B, G, Eigen::Vector4d(1, -1, 0.5, 2), Eigen::Vector2d(0.3, 1.2),
                    Eigen::Vector2d(25, 60)});
  for (const Plant& p : plants) {
    for (const double T : {1e-3, 5e-3, 1e-2}) {
      SCOPED_TRACE("m = " + std::to_string(p.G.rows()) + ", T = " + std::to_string(T));
      const linalg::SampledModel model = linalg::c2d(p.A, p.B, T);
      const std::unique_ptr<Controller> c =
          make_sampled_controller(gains_of(p.G, p.B), model, make_exponential_reaching(p.eps, p.q),
                                  make_no_smoothing(), Discretization::kExplicit, {});
      const int samples = 6000;
      const Eigen::MatrixXd s = fly_sampled(*c, model, p.x0, samples);
      for (Eigen::Index i = 0; i < s.rows(); ++i) {
        const double amplitude = p.eps(i) * T / (2.0 - p.q(i) * T);
        for (int k = samples - 4; k < samples; ++k) {
          EXPECT_NEAR(std::abs(s(i, k)), amplitude, 1e-12 * amplitude) << "channel " << i;
          EXPECT_LT(s(i, k) * s(i, k - 1), 0.0) << "the sign alternates every sample";
        }
      }
    }
  }
}

// ṡ = u + d with a constant |d| ≤ 0.9 k, flown by the simulator (RK4 is exact here), from
// s = kRelayStart.
constexpr double kRelayStart = 0.1;

struct RelayRun {
  Eigen::VectorXd u, s;  // Per control sample, from the trajectory.
};

RelayRun fly_relay(Discretization d, bool predict, double k, double disturbance, double T,
                   int delay = 0) {
  LinearTestPlant plant(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1));
  plant.configure({});
  const Eigen::MatrixXd G = Eigen::MatrixXd::Ones(1, 1);
  SlidingModeGains g = gains_of(G, Eigen::MatrixXd::Ones(1, 1));
  std::unique_ptr<Controller> c;
  if (d == Discretization::kEmulated) {
    g.L.setZero();
    c = make_sliding_mode_controller(g,
                                     make_constant_rate_reaching(Eigen::VectorXd::Constant(1, k)),
                                     make_no_smoothing(), NonlinearOn::kError);
  } else {
    SampledLawOptions o;
    o.predict_disturbance = predict;
    o.delay = delay;
    c = make_sampled_controller(g, linalg::c2d(Eigen::MatrixXd::Zero(1, 1), G, T),
                                make_constant_rate_reaching(Eigen::VectorXd::Constant(1, k)),
                                make_no_smoothing(), d, o);
  }
  SimulationOptions options;
  options.dt = T;
  options.control_period = T;
  options.control_delay = delay;
  options.t_final = 2.0;
  options.x0 = Eigen::VectorXd::Constant(1, kRelayStart);
  options.disturbance.signal = make_step_reference(disturbance);
  options.disturbance.input = 0;
  const SimulationResult r = simulate(plant, *c, {}, options);
  EXPECT_TRUE(r.completed()) << r.message;
  const auto& data = r.trajectory.data;
  return {data.col(2).head(data.rows() - 1), data.col(3).head(data.rows() - 1)};
}

// Acary, Brogliato & Orlov 2012: with the disturbance predicted from the last sample, the
// implicit relay holds s = 0 exactly and u = −d, with no switching; the emulated relay
// switches ±k at every sample in the same loop.
TEST(ImplicitRelay, CancelsAConstantDisturbanceExactlyWithoutSwitching) {
  const double k = 2.0, T = 1e-3;
  for (const double d : {0.9 * k, -0.5 * k, 0.0}) {
    SCOPED_TRACE("d = " + std::to_string(d));
    const RelayRun implicit = fly_relay(Discretization::kImplicit, true, k, d, T);
    const Eigen::Index n = implicit.s.size();
    // Reaching at the rate k − |d| at worst, then two samples to learn d.
    const Eigen::Index from = static_cast<Eigen::Index>(kRelayStart / (k - std::abs(d)) / T) + 3;
    ASSERT_LT(from, n / 2);
    for (Eigen::Index i = from; i < n; ++i) {
      ASSERT_NEAR(implicit.s(i), 0.0, 1e-12) << "sample " << i;
      ASSERT_NEAR(implicit.u(i), -d, 1e-12 * k) << "sample " << i;
    }
    const RelayRun explicit_relay = fly_relay(Discretization::kEmulated, true, k, d, T);
    int switches = 0;
    for (Eigen::Index i = from + 1; i < n; ++i) {
      EXPECT_NEAR(std::abs(explicit_relay.u(i)), k, 1e-12);
      switches += explicit_relay.u(i) * explicit_relay.u(i - 1) < 0.0;
    }
    // The sampled relay's limit cycle: one sample up at the rate k + |d|, (k + |d|) / (k − |d|)
    // down at k − |d|: two switches per 2k / (k − |d|) samples, every sample when d = 0.
    const double rate = (k - std::abs(d)) / k;
    EXPECT_GT(switches, 0.8 * rate * static_cast<double>(n - from - 1))
        << "the emulated relay chatters at the sample rate";
  }
}

// Without the prediction the implicit relay still does not switch: it rests at s = T d, the
// disturbance of one sample, with u = −d (Acary & Brogliato 2010).
TEST(ImplicitRelay, WithoutPredictionRestsAtTheDisturbanceOfOneSample) {
  const double k = 2.0, d = 1.5, T = 2e-3;
  const RelayRun r = fly_relay(Discretization::kImplicit, false, k, d, T);
  for (Eigen::Index i = r.s.size() / 2; i < r.s.size(); ++i) {
    ASSERT_NEAR(r.s(i), T * d, 1e-12) << "sample " << i;
    ASSERT_NEAR(r.u(i), -d, 1e-9) << "sample " << i;
  }
}

// A computation delay of 1 or 3 samples is predicted over the inputs in flight: s = 0 exactly
// all the same, once the disturbance is learnt, and u = −d. (Three samples of a disturbance of
// 0.8 k move s by 4 T d = 1.6 T k, beyond the relay's one-sample reach T k: the prediction
// itself brings it back within reach.)
TEST(ImplicitRelay, PredictsAComputationDelay) {
  const double k = 2.0, T = 1e-3;
  for (const int delay : {1, 3}) {
    for (const double d : {0.3, 0.8}) {
      SCOPED_TRACE("delay = " + std::to_string(delay) + ", d = " + std::to_string(d));
      const RelayRun r = fly_relay(Discretization::kImplicit, true, k, d, T, delay);
      for (Eigen::Index i = r.s.size() / 2; i < r.s.size(); ++i) {
        ASSERT_NEAR(r.s(i), 0.0, 1e-12) << "sample " << i;
        ASSERT_NEAR(r.u(i), -d, 1e-9) << "sample " << i;
      }
    }
  }
}

// Each implicit step solves its own backward-Euler inclusion: the step of s to s' = z is
// T (Φ z + ψ) with ψ in the set-valued law at z (for the unit-vector law, after its linear
// part's own backward-Euler step).
TEST(ImplicitSteps, SolveTheirInclusions) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const double T = 5e-3;
  // The unit-vector law with a non-normal Λ (so P1 is not a multiple of I).
  const Eigen::Matrix3d lambda = (Eigen::Matrix3d() << -4, 3, 0, 0, -2, 1, 0.5, 0, -6).finished();
  const double rho = 40.0;
  const Eigen::MatrixXd P1 = linalg::lyap(lambda.transpose(), Eigen::Matrix3d::Identity());
  std::unique_ptr<ReachingLaw> uv = make_unit_vector_reaching(lambda, rho);
  uv->prepare_implicit(T);
  int zero = 0, nonzero = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Eigen::Vector3d s;
    for (int i = 0; i < 3; ++i) s(i) = uniform(rng) * (trial % 2 ? 0.5 : 5e-3);
    Eigen::VectorXd z(3);
    uv->implicit_step(s, T, z);
    ASSERT_LE(uv->implicit_iterations(), uv->implicit_iteration_bound());
    // The linear part first, ŝ = (I − T Λ)⁻¹ s; then ψ = (z − ŝ) / T must be −ρ P1 ν with
    // ν = P1 z / ‖P1 z‖, or ‖ν‖ ≤ 1 at z = 0.
    const Eigen::Vector3d s_hat = (Eigen::Matrix3d::Identity() - T * lambda).inverse() * s;
    const Eigen::Vector3d psi = (z - s_hat) / T;
    const Eigen::Vector3d nu = -P1.inverse() * psi / rho;
    if (z.norm() == 0.0) {
      ++zero;
      EXPECT_LE(nu.norm(), 1.0 + 1e-12);
    } else {
      ++nonzero;
      const Eigen::Vector3d unit = P1 * z / (P1 * z).norm();
      EXPECT_LE((nu - unit).norm(), 1e-9) << "trial " << trial;
    }
  }
  EXPECT_GT(zero, 50);
  EXPECT_GT(nonzero, 50);

  // Exponential: (1 + T q) z ∈ s − T k Sgn z, per channel.
  const Eigen::Vector2d k(0.7, 2.0), q(3.0, 0.5);
  std::unique_ptr<ReachingLaw> ex = make_exponential_reaching(k, q);
  // Super-twisting: z = s + T(−k1 |z|^½ ν + w'), w' = w − T k2 ν, with w from the last step.
  const Eigen::Vector2d k1(1.5, 3.0), k2(1.1, 4.0);
  std::unique_ptr<ReachingLaw> st = make_super_twisting_reaching(k1, k2);
  Eigen::Vector2d w = Eigen::Vector2d::Zero();
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Vector2d s(uniform(rng) * (trial % 2 ? 0.1 : 1e-4), uniform(rng) * 1e-2);
    Eigen::VectorXd z(2);
    ex->implicit_step(s, T, z);
    for (int i = 0; i < 2; ++i) {
      const double nu = ((s(i) - (1.0 + T * q(i)) * z(i)) / (T * k(i)));
      if (z(i) == 0.0) {
        EXPECT_LE(std::abs(nu), 1.0 + 1e-12);
      } else {
        EXPECT_NEAR(nu, std::copysign(1.0, z(i)), 1e-9);
      }
    }
    st->implicit_step(s, T, z);
    for (int i = 0; i < 2; ++i) {
      // From z − s − T w = −T k1 |z|^½ ν − T² k2 ν:
      const double nu =
          -(z(i) - s(i) - T * w(i)) / (T * k1(i) * std::sqrt(std::abs(z(i))) + T * T * k2(i));
      if (z(i) == 0.0) {
        EXPECT_LE(std::abs(nu), 1.0 + 1e-12);
      } else {
        EXPECT_NEAR(nu, std::copysign(1.0, z(i)), 1e-9);
      }
      w(i) -= T * k2(i) * nu;
    }
  }
}

// Utkin's discrete equivalent control: s[k+1] = 0 whenever the limits allow it, and otherwise
// the input correction keeps its direction, scaled into the limits.
TEST(DiscreteEquivalent, PlacesZeroInOneSampleOrScalesIntoTheLimits) {
  const Eigen::MatrixXd A = (Eigen::MatrixXd(3, 3) << 0, 1, 0, 0, 0, 1, -1, -2, -1).finished();
  const Eigen::MatrixXd B = (Eigen::MatrixXd(3, 2) << 0, 0, 1, 0, 0.5, 1).finished();
  const Eigen::MatrixXd G = (Eigen::MatrixXd(2, 3) << 1, 1, 0, 0, 0.5, 1).finished();
  const double T = 1e-2;
  const linalg::SampledModel model = linalg::c2d(A, B, T);
  SampledLawOptions o;
  o.u_min = Eigen::Vector2d(-3.0, -1.0);
  o.u_max = Eigen::Vector2d(3.0, 1.0);
  std::unique_ptr<Controller> c =
      make_sampled_controller(gains_of(G, B), model, make_discrete_equivalent_reaching(2),
                              make_no_smoothing(), Discretization::kExplicit, o);
  const Eigen::VectorXd r(0);
  Eigen::VectorXd x = Eigen::Vector3d(0.5, -0.2, 0.1), u(2), s(2);
  const Eigen::Matrix2d GGamma = G * model.Gamma;
  int scaled = 0, placed = 0;
  for (int k = 0; k < 400; ++k) {
    c->sample(x, r, T, u, s);
    const Eigen::Vector2d deadbeat = -GGamma.inverse() * (G * model.Phi * x);
    const bool within = (deadbeat.array().abs() <= o.u_max.array()).all();
    if (within) {
      ++placed;
      EXPECT_LE((u - deadbeat).norm(), 1e-12 * (1.0 + deadbeat.norm()));
    } else {
      ++scaled;
      EXPECT_LE((u.array().abs() - o.u_max.array()).maxCoeff(), 1e-12);
      // The same direction: u ∥ deadbeat.
      EXPECT_NEAR(u(0) * deadbeat(1) - u(1) * deadbeat(0), 0.0, 1e-12 * deadbeat.squaredNorm());
      EXPECT_GT(u.dot(deadbeat), 0.0);
    }
    x = (model.Phi * x + model.Gamma * u).eval();
    if (within) {
      EXPECT_LE((G * x).norm(), 1e-12);
    }
  }
  EXPECT_GT(scaled, 0);
  EXPECT_GT(placed, 100);
}

TEST(SampledController, RefusesWhatItCannotFly) {
  const Eigen::MatrixXd A = (Eigen::MatrixXd(2, 2) << 0, 1, 0, 0).finished();
  const Eigen::MatrixXd B = Eigen::Vector2d(0, 1);
  const Eigen::MatrixXd G = (Eigen::MatrixXd(1, 2) << 2, 1).finished();
  const double T = 0.01;
  const linalg::SampledModel model = linalg::c2d(A, B, T);
  const auto make = [&](std::unique_ptr<ReachingLaw> law, Discretization d,
                        const Eigen::MatrixXd& surface) {
    return test::message_of([&] {
      (void)make_sampled_controller(gains_of(surface, B), model, std::move(law),
                                    make_no_smoothing(), d, {});
    });
  };
  // (1 − qT) = −2: the explicit step of the linear part diverges.
  EXPECT_THAT(make(make_exponential_reaching(Eigen::VectorXd::Ones(1),
                                             Eigen::VectorXd::Constant(1, 3.0 / T)),
                   Discretization::kExplicit, G),
              HasSubstr("spectral radius is 2"));
  EXPECT_THAT(
      make(make_power_rate_reaching(Eigen::VectorXd::Ones(1), 0.5), Discretization::kImplicit, G),
      HasSubstr("has no implicit discretization"));
  // A surface the sampled input does not reach: G Γ = 0.
  const Eigen::MatrixXd none = (Eigen::MatrixXd(1, 2) << 0, 0).finished();
  EXPECT_THAT(
      make(make_constant_rate_reaching(Eigen::VectorXd::Ones(1)), Discretization::kImplicit, none),
      HasSubstr("cannot place s at the next sample"));
  EXPECT_THAT(
      make(make_constant_rate_reaching(Eigen::VectorXd::Ones(1)), Discretization::kEmulated, G),
      HasSubstr("emulated"));
}

}  // namespace sampled_law_test
}  // namespace
}  // namespace smc
