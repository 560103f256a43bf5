// The adaptive switching gain (Plestan, Shtessel, Brégeault & Poznyak 2010) against its
// formula and in a loop of its own: m double integrators p'' = B (u + d) under a constant
// matched disturbance d, on the surface s = diag(c) p + diag(g) v, sampled every Ts with u
// held and integrated exactly. In s the disturbance is G B d, so channel i needs a switching
// gain of |(G B d)_i|: the adapted gain settles within 20% of it, where the fixed law must be
// given the worst-case bound, and the input chatters far less at the same tracking error.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/core/reaching_law.h>
#include <smc/core/reference.h>
#include <smc/core/simulation.h>
#include <smc/core/smoothing.h>
#include <smc/study/evaluate.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "support/component_examples.h"

namespace smc {
namespace {
namespace adaptive_gain_test {

using ::testing::HasSubstr;

const ReachingLawComponent& component() {
  return find_component(reaching_laws(), "adaptive_gain", "reaching law");
}

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (const double x : values) v(i++) = x;
  return v;
}

// The adapted gain K, read through the law: with the exact sign, ψ(1) = −K.
Eigen::VectorXd gain(const ReachingLaw& law) {
  const std::unique_ptr<Smoothing> exact = make_no_smoothing();
  Eigen::VectorXd psi(law.size());
  law.psi(Eigen::VectorXd::Ones(law.size()), *exact, psi);
  return -psi;
}

// --- The formula. ---------------------------------------------------------------------------

TEST(AdaptiveGain, PsiIsMinusTheGainTimesTheSmoothedSign) {
  ParameterSet p;
  p.set("k0", vec({2.0, 0.5}));
  p.set("gamma", 10.0);
  p.set("epsilon", 0.1);
  p.set("q", vec({3.0, 0.0}));
  const auto law = component().build(p, 2);
  EXPECT_EQ(law->name(), "adaptive_gain");
  EXPECT_EQ(law->Phi(), Eigen::Vector2d(-3.0, 0.0).asDiagonal().toDenseMatrix());
  Eigen::VectorXd psi(2);
  law->psi(Eigen::Vector2d(0.3, -4.0), *make_no_smoothing(), psi);
  EXPECT_EQ(psi, Eigen::Vector2d(-2.0, 0.5));
  law->psi(Eigen::Vector2d(0.3, -4.0), *make_tanh(0.5), psi);
  EXPECT_DOUBLE_EQ(psi(0), -2.0 * std::tanh(0.3 / 0.5));
  EXPECT_DOUBLE_EQ(psi(1), 0.5 * std::tanh(4.0 / 0.5));
}

// K_{k+1} = clamp(K_k + Ts γ |s| sgn(|s| − ε), k_min, k_max), channel by channel, whatever
// the smoothing; reset() returns to k0.
TEST(AdaptiveGain, TheGainIntegratesItsLawAtTheSamplesBetweenFloorAndCeiling) {
  ParameterSet p;
  p.set("k0", 1.0);
  p.set("gamma", vec({10.0, 4.0}));
  p.set("epsilon", vec({0.1, 0.5}));
  p.set("k_min", 1.04);
  p.set("k0", 1.05);
  p.set("k_max", 1.2);
  const auto law = component().build(p, 2);
  const auto smoothing = make_tanh(0.3);
  const double Ts = 0.01;
  EXPECT_EQ(gain(*law), Eigen::Vector2d(1.05, 1.05));
  law->advance(Eigen::Vector2d(0.5, -1.0), *smoothing, Ts);  // Both outside: grow.
  EXPECT_DOUBLE_EQ(gain(*law)(0), 1.05 + Ts * 10.0 * 0.5);
  EXPECT_DOUBLE_EQ(gain(*law)(1), 1.05 + Ts * 4.0 * 1.0);
  law->advance(Eigen::Vector2d(-0.05, 0.5), *smoothing, Ts);  // Inside; on the band: hold.
  EXPECT_DOUBLE_EQ(gain(*law)(0), 1.05 + Ts * 10.0 * 0.5 - Ts * 10.0 * 0.05);
  EXPECT_DOUBLE_EQ(gain(*law)(1), 1.05 + Ts * 4.0 * 1.0);
  for (int k = 0; k < 100; ++k) law->advance(Eigen::Vector2d(0.09, 4.0), *smoothing, Ts);
  EXPECT_EQ(gain(*law), Eigen::Vector2d(1.04, 1.2));  // The floor, the ceiling.
  law->reset();
  EXPECT_EQ(gain(*law), Eigen::Vector2d(1.05, 1.05));
}

// With a ceiling the switching term (G B)⁻¹ ψ peaks at Σ_j |(G B)⁻¹_ij| k_max_j at input i;
// without one it has no bound (as super-twisting's).
TEST(AdaptiveGain, TheCeilingIsWhatTheSwitchingTermIsWorthAtTheActuator) {
  LinearModel model;  // Two double integrators coupled through B.
  model.A = Eigen::MatrixXd::Zero(4, 4);
  model.A.topRightCorner(2, 2).setIdentity();
  model.B = Eigen::MatrixXd::Zero(4, 2);
  model.B.bottomRows(2) << 2.0, 0.5, -0.4, 1.5;
  model.state_names = {"p1", "p2", "v1", "v2"};
  model.input_names = {"u1", "u2"};
  study::Problem problem;
  problem.law.name = "adaptive_gain";
  problem.law.parameters.set("k0", 0.5);
  problem.law.parameters.set("gamma", 10.0);
  problem.law.parameters.set("epsilon", 0.01);
  problem.law.parameters.set("k_max", vec({3.0, 2.0}));
  const Design with = study::design_problem(problem, model);
  ASSERT_TRUE(with.law.switching_peak.has_value());
  const Eigen::MatrixXd GB = with.surface.G * model.B;
  const double det = GB(0, 0) * GB(1, 1) - GB(0, 1) * GB(1, 0);
  const Eigen::Matrix2d W_abs = (Eigen::Matrix2d() << std::abs(GB(1, 1)), std::abs(GB(0, 1)),
                                 std::abs(GB(1, 0)), std::abs(GB(0, 0)))
                                    .finished() /
                                std::abs(det);
  const Eigen::Vector2d expected = W_abs * Eigen::Vector2d(3.0, 2.0);
  EXPECT_NEAR((*with.law.switching_peak - expected).norm(), 0.0, 1e-12 * expected.norm());
  problem.law.parameters = parameter_set({{"k0", 0.5}, {"gamma", 10.0}, {"epsilon", 0.01}});
  EXPECT_FALSE(study::design_problem(problem, model).law.switching_peak.has_value());
}

// --- Bad input: each parameter out of its range is named. -----------------------------------

TEST(AdaptiveGain, EachParameterOutOfRangeIsNamed) {
  struct Bad {
    std::vector<std::pair<std::string, ParameterValue>> set;
    std::string parameter;
    std::string says;
  };
  const std::vector<Bad> bad = {
      {{{"k0", -1.0}}, "k0", ">= 0"},
      {{{"k0", 0.5}, {"k_min", 1.0}}, "k0", ">= k_min (1)"},
      {{{"k0", 5.0}, {"k_max", 4.0}}, "k0", "<= k_max (4)"},
      {{{"gamma", 0.0}}, "gamma", "> 0"},
      {{{"gamma", vec({1.0, -2.0})}}, "gamma", "got -2 in channel 2"},
      {{{"epsilon", 0.0}}, "epsilon", "> 0"},
      {{{"k_min", -0.1}}, "k_min", ">= 0"},
      {{{"k_max", 0.0}, {"k0", 0.0}}, "k_max", "> 0"},
      {{{"k_min", 2.0}, {"k0", 2.0}, {"k_max", 1.5}}, "k_max", ">= k_min (2)"},
      {{{"q", -1.0}}, "q", ">= 0"},
      {{{"epsilon", vec({0.1, 0.1, 0.1})}}, "epsilon", "one per sliding variable"},
  };
  for (const Bad& b : bad) {
    ParameterSet p = parameter_set({{"k0", 1.0}, {"gamma", 10.0}, {"epsilon", 0.1}});
    for (const auto& [name, value] : b.set) p.set(name, value);
    SCOPED_TRACE(b.parameter + " " + b.says);
    try {
      (void)component().build(p, 2);
      ADD_FAILURE() << "accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.component(), "adaptive_gain");
      EXPECT_EQ(e.parameter(), b.parameter);
      EXPECT_THAT(e.detail(), HasSubstr(b.says));
    }
  }
}

// --- The proofs, in a loop of the test's own. ----------------------------------------------

struct Loop {
  Eigen::MatrixXd B;  // m×m: p'' = B (u + d).
  Eigen::VectorXd c, g;
  Eigen::VectorXd p0;
  std::function<Eigen::VectorXd(double)> d;  // The disturbance, in input units.
  double Ts = 1e-3;
  double t_final = 20.0;
};

struct Flight {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> u, p, K;
};

// Flies `law` with `smoothing`: at each sample s = c∘p + g∘v, u = W (Φ s − c∘v + ψ(s)) with
// W = (diag(g) B)⁻¹, so that ṡ = Φ s + ψ + diag(g) B d at the sample; then u is held over Ts
// and the double integrators are integrated exactly.
Flight fly(const Loop& loop, ReachingLaw& law, const Smoothing& smoothing) {
  const Eigen::Index m = loop.c.size();
  const Eigen::MatrixXd W = (loop.g.asDiagonal() * loop.B).inverse();
  Eigen::VectorXd p = loop.p0, v = Eigen::VectorXd::Zero(m), psi(m);
  Flight f;
  law.reset();
  const long steps = std::lround(loop.t_final / loop.Ts);
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * loop.Ts;
    const Eigen::VectorXd s = loop.c.cwiseProduct(p) + loop.g.cwiseProduct(v);
    law.psi(s, smoothing, psi);
    const Eigen::VectorXd u = W * (law.Phi() * s - loop.c.cwiseProduct(v) + psi);
    f.t.push_back(t);
    f.u.push_back(u);
    f.p.push_back(p);
    f.K.push_back(gain(law));
    law.advance(s, smoothing, loop.Ts);
    const Eigen::VectorXd a = loop.B * (u + loop.d(t));
    p += loop.Ts * v + 0.5 * loop.Ts * loop.Ts * a;
    v += loop.Ts * a;
  }
  return f;
}

// The level channel i needs: |(G B d)_i| = |g_i (B d)_i|.
Eigen::VectorXd needed(const Loop& loop, double t) {
  return loop.g.cwiseProduct(loop.B * loop.d(t)).cwiseAbs();
}

// Over t >= from: the smallest and largest K_i, Σ |Δu_j| and max |p_i|; over the whole
// flight: the rms of p_i.
struct Window {
  Eigen::VectorXd k_low, k_high, total_variation, max_error, rms_error, mean_k;
};

Window window(const Flight& f, double from, double to = 1e300) {
  const Eigen::Index m = f.p.front().size();
  Window w{Eigen::VectorXd::Constant(m, 1e300),
           Eigen::VectorXd::Constant(m, -1e300),
           Eigen::VectorXd::Zero(m),
           Eigen::VectorXd::Zero(m),
           Eigen::VectorXd::Zero(m),
           Eigen::VectorXd::Zero(m)};
  long count = 0;
  for (std::size_t k = 0; k < f.t.size(); ++k) {
    w.rms_error += f.p[k].cwiseAbs2();
    if (f.t[k] < from || f.t[k] >= to) continue;
    ++count;
    w.k_low = w.k_low.cwiseMin(f.K[k]);
    w.k_high = w.k_high.cwiseMax(f.K[k]);
    w.mean_k += f.K[k];
    w.max_error = w.max_error.cwiseMax(f.p[k].cwiseAbs());
    if (k + 1 < f.t.size() && f.t[k + 1] < to)
      w.total_variation += (f.u[k + 1] - f.u[k]).cwiseAbs();
  }
  w.rms_error = (w.rms_error / static_cast<double>(f.t.size())).cwiseSqrt();
  w.mean_k /= static_cast<double>(count);
  return w;
}

std::unique_ptr<ReachingLaw> adaptive(const Eigen::VectorXd& k0, const Eigen::VectorXd& gamma,
                                      const Eigen::VectorXd& epsilon,
                                      const Eigen::VectorXd& k_max) {
  ParameterSet p;
  p.set("k0", k0);
  p.set("gamma", gamma);
  p.set("epsilon", epsilon);
  p.set("k_max", k_max);
  return component().build(p, k0.size());
}

std::unique_ptr<ReachingLaw> fixed(const Eigen::VectorXd& k) {
  ParameterSet p;
  p.set("k", k);
  return find_component(reaching_laws(), "constant_rate", "reaching law").build(p, k.size());
}

// The relay (no smoothing) sampled at 1 kHz, the worst-case bound 3 times what d needs. The
// band ε is above the sampled relay's own band Ts (k_max + |G B d|), so that the gain can
// come down from its ceiling; what it promises is |s| ≈ ε, and so |p| of the order of ε / c.
void expect_adapts_and_chatters_less(const Loop& loop, const Eigen::VectorXd& gamma,
                                     const Eigen::VectorXd& epsilon) {
  const Eigen::VectorXd level = needed(loop, 0.0);
  const Eigen::VectorXd worst = 3.0 * level;
  const auto exact = make_no_smoothing();
  const auto a = adaptive(0.1 * level, gamma, epsilon, worst);
  const auto f = fixed(worst);
  const Flight adapted = fly(loop, *a, *exact), relay = fly(loop, *f, *exact);
  const double settled = 0.5 * loop.t_final;
  const Window wa = window(adapted, settled), wf = window(relay, settled);
  for (Eigen::Index i = 0; i < level.size(); ++i) {
    SCOPED_TRACE("channel " + std::to_string(i + 1));
    // The gain the disturbance needs, within 20%, over the whole second half.
    EXPECT_GT(wa.k_low(i), 0.8 * level(i));
    EXPECT_LT(wa.k_high(i), 1.2 * level(i));
    // Input i chatters at least 2x less (far more: the relay switches at the gain's size).
    EXPECT_GE(wf.total_variation(i), 2.0 * wa.total_variation(i));
    // The same tracking error over the flight (the reaching transient is the same: the
    // adapted gain reaches its ceiling within it) ...
    EXPECT_NEAR(wa.rms_error(i) / wf.rms_error(i), 1.0, 0.05);
    // ... and, sliding, both within the accuracy the band allows, ε / c.
    EXPECT_LT(wa.max_error(i), epsilon(i) / loop.c(i));
    EXPECT_LT(wf.max_error(i), epsilon(i) / loop.c(i));
    std::cout << "[ adaptive ] channel " << i + 1 << ": needed " << level(i) << ", adapted in ["
              << wa.k_low(i) << ", " << wa.k_high(i) << "] (mean " << wa.mean_k(i)
              << "), worst case " << worst(i) << "; TV of u over the second half "
              << wa.total_variation(i) << " vs " << wf.total_variation(i) << " ("
              << wf.total_variation(i) / wa.total_variation(i) << "x); rms |p| " << wa.rms_error(i)
              << " vs " << wf.rms_error(i) << ", final max |p| " << wa.max_error(i) << " vs "
              << wf.max_error(i) << "\n";
  }
}

// One channel: |G B| = 4, the surface s = 2 p + 0.5 v from p = 1, over `t_final`.
Loop one_channel(double t_final) {
  Loop loop;
  loop.B = Eigen::MatrixXd::Constant(1, 1, 4.0);
  loop.c = vec({2.0});
  loop.g = vec({0.5});
  loop.p0 = vec({1.0});
  loop.t_final = t_final;
  return loop;
}

TEST(AdaptiveGain, OneChannelSettlesAtTheDisturbanceAndChattersLessThanTheWorstCase) {
  Loop loop = one_channel(20.0);  // G B = 2: d = 0.375 needs K = 0.75.
  loop.d = [](double) { return vec({0.375}); };
  expect_adapts_and_chatters_less(loop, vec({1000.0}), vec({3e-3}));
}

TEST(AdaptiveGain, EachChannelSettlesAtItsOwnShareOfTheDisturbance) {
  Loop loop;
  loop.B = (Eigen::MatrixXd(2, 2) << 2.0, 0.5, -0.4, 1.5).finished();
  loop.c = vec({2.0, 3.0});
  loop.g = vec({0.5, 1.0});
  loop.p0 = vec({1.0, -0.5});
  loop.d = [](double) { return vec({0.9, -0.6}); };  // |G B d| = (0.75, 1.26).
  expect_adapts_and_chatters_less(loop, vec({1000.0, 500.0}), vec({3e-3, 6e-3}));
}

// The gain follows the disturbance: when d drops to a third, K comes down to what it needs.
TEST(AdaptiveGain, TheGainFollowsTheDisturbanceDown) {
  Loop loop = one_channel(30.0);
  loop.d = [](double t) { return vec({t < 15.0 ? 0.375 : 0.125}); };
  const auto law = adaptive(vec({0.075}), vec({1000.0}), vec({3e-3}), vec({2.25}));
  const Flight f = fly(loop, *law, *make_no_smoothing());
  const Window before = window(f, 8.0, 15.0), after = window(f, 23.0);
  EXPECT_NEAR(before.mean_k(0) / needed(loop, 0.0)(0), 1.0, 0.2);
  EXPECT_NEAR(after.mean_k(0) / needed(loop, 20.0)(0), 1.0, 0.2);
}

// With a smoothed sign the loop settles where |s| = ε: inside the layer K sign(s) = |G B d|,
// so K = |G B d| / tanh(ε / φ) for tanh, K = |G B d| for saturation with ε >= φ, and
// K = |G B d| (1 + δ / ε) for unit_vector_delta.
TEST(AdaptiveGain, SmoothedTheGainSettlesWhereTheBandMeetsTheLayer) {
  Loop loop = one_channel(30.0);
  loop.d = [](double) { return vec({0.375}); };
  const double level = needed(loop, 0.0)(0), width = 0.02;
  {
    const auto law = adaptive(vec({0.25}), vec({20.0}), vec({2.0 * width}), vec({2.25}));
    const Window w = window(fly(loop, *law, *make_tanh(width)), 20.0);
    const double expected = level / std::tanh(2.0);
    EXPECT_GT(w.k_low(0), 0.95 * expected);
    EXPECT_LT(w.k_high(0), 1.05 * expected);
  }
  {
    const auto law = adaptive(vec({0.25}), vec({20.0}), vec({width}), vec({2.25}));
    const Window w = window(fly(loop, *law, *make_saturation(width)), 20.0);
    EXPECT_GT(w.k_low(0), 0.95 * level);
    EXPECT_LT(w.k_high(0), 1.05 * level);
  }
  {
    loop.t_final = 60.0;
    const auto law = adaptive(vec({0.25}), vec({20.0}), vec({width}), vec({2.25}));
    const Window w = window(fly(loop, *law, *make_unit_vector_delta(width)), 40.0);
    EXPECT_GT(w.k_low(0), 0.95 * 2.0 * level);
    EXPECT_LT(w.k_high(0), 1.05 * 2.0 * level);
  }
}

// The same through the simulator, on the example plant x1'' = u + d (components' tests): the
// designed controller flies the law, and the gain is read back from what it commands. With the
// relay, u = L x + (G B)⁻¹ ψ and |ψ| = K, so K = |G B (u − L x)| at every sample.
TEST(AdaptiveGain, FlownByTheSimulatorTheGainIsWhatTheDisturbanceNeeds) {
  test::ExamplePlant plant;
  plant.configure({});
  const double d = 1.0;
  const auto fly_law = [&](const std::string& law, const ParameterSet& parameters) {
    study::Problem problem;
    problem.law = {law, parameters};
    problem.smoothing.name = "none";
    const Design design = study::design_problem(problem, test::example_model());
    const std::unique_ptr<Controller> controller = study::make_controller(problem, design);
    SimulationOptions options;
    options.t_final = 20.0;
    options.dt = test::kExampleDt;
    options.x0 = Eigen::Vector2d(1.0, 0.0);
    options.disturbance.signal = make_step_reference(d);
    options.disturbance.input = 0;
    SimulationResult r = simulate(plant, *controller, {}, options);
    EXPECT_TRUE(r.completed()) << r.message;
    return std::make_pair(design, std::move(r));
  };
  // The level, from the designed surface (the same for every law): G B d.
  study::Problem probe;
  probe.law = {"constant_rate", parameter_set({{"k", 1.0}})};
  const double GB = (study::design_problem(probe, test::example_model()).surface.G *
                     test::example_model().B)(0, 0);
  const double level = std::abs(GB * d), worst = 3.0 * level;
  const auto [adaptive_design, adapted] = fly_law(
      "adaptive_gain",
      parameter_set({{"k0", 0.1 * level}, {"gamma", 500.0}, {"epsilon", 5e-3}, {"k_max", worst}}));
  const auto [relay_design, relay] = fly_law("constant_rate", parameter_set({{"k", worst}}));
  const auto& data = adapted.trajectory.data;  // t, x1, x2, u, s1, actual_u
  const Eigen::RowVector2d L = adaptive_design.L;
  double low = 1e300, high = 0.0, iae_adapted = 0.0, iae_relay = 0.0;
  for (Eigen::Index k = 0; k < data.rows(); ++k) {
    iae_adapted += std::abs(data(k, 1)) * test::kExampleDt;
    iae_relay += std::abs(relay.trajectory.data(k, 1)) * test::kExampleDt;
    if (data(k, 0) < 10.0 || data(k, 4) == 0.0) continue;
    const double K = std::abs(GB * (data(k, 3) - L.dot(data.row(k).segment(1, 2))));
    low = std::min(low, K);
    high = std::max(high, K);
  }
  EXPECT_GT(low, 0.8 * level);
  EXPECT_LT(high, 1.2 * level);
  const double tv_adapted = adapted.metrics.inputs.at(0).total_variation_rate;
  const double tv_relay = relay.metrics.inputs.at(0).total_variation_rate;
  EXPECT_GE(tv_relay, 2.0 * tv_adapted);
  EXPECT_NEAR(iae_adapted / iae_relay, 1.0, 0.05);
  std::cout << "[ adaptive ] simulator: needed " << level << ", adapted in [" << low << ", " << high
            << "]; TV rate after reaching " << tv_adapted << " vs " << tv_relay << " ("
            << tv_relay / tv_adapted << "x); IAE of x1 " << iae_adapted << " vs " << iae_relay
            << "\n";
}

}  // namespace adaptive_gain_test
}  // namespace
}  // namespace smc
