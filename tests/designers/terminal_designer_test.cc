// The terminal and nonsingular terminal surfaces (Feng, Yu & Man 2002), flown by the simulator
// on second-order plants defined here: the reaching and convergence times against their closed
// forms (the terminal surface's reaching, t_r = |s(0)| / k, and both surfaces' sliding motion,
// ė = −c sig(e)^(q/p)), the nonsingular surface's reaching against an independent loop, the
// control's bound where the plain terminal surface's is not, and every refusal.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/design.h>
#include <smc/core/reaching_law.h>
#include <smc/core/simulation.h>
#include <smc/core/smoothing.h>
#include <smc/core/terminal_controller.h>
#include <smc/designers/designers.h>
#include <smc/designers/terminal.h>
#include <cmath>
#include <string>
#include <vector>

namespace smc {
namespace {
namespace terminal_test {

using ::testing::HasSubstr;

// ẋ = A x + B u, with the states and inputs named.
class LinearPlant final : public Plant {
 public:
  LinearPlant(Eigen::MatrixXd A, Eigen::MatrixXd B, std::vector<std::string> states)
      : A_(std::move(A)), B_(std::move(B)), states_(std::move(states)) {
    configure(ParameterSet{});
  }

 protected:
  PlantInfo do_info() const override {
    PlantInfo info;
    info.name = "linear_test";
    info.version = "1";
    info.state_names = states_;
    info.state_units.assign(states_.size(), "");
    for (Eigen::Index j = 0; j < B_.cols(); ++j)
      info.input_names.push_back("u" + std::to_string(j));
    info.input_units.assign(info.input_names.size(), "");
    return info;
  }
  LinearModel do_linear_model() const override {
    const PlantInfo i = do_info();
    return {A_, B_, i.state_names, i.input_names};
  }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    dx = A_ * x + B_ * u;
  }

 private:
  Eigen::MatrixXd A_, B_;
  std::vector<std::string> states_;
};

double sig(double z, double a) {
  return std::copysign(std::pow(std::abs(z), a), z);
}

struct Case {
  std::string designer;  // "terminal" or "nonsingular_terminal"
  Eigen::MatrixXd A, B;  // n = 2m: positions first, then rates; or with positions named
  std::vector<std::string> states;
  std::vector<std::string> positions;  // empty: the default
  Eigen::VectorXd beta;
  int p, q;
  Eigen::VectorXd k;  // constant_rate's rate per channel
  Eigen::VectorXd x0;
};

struct Flight {
  Design design;
  Eigen::VectorXd t;
  Eigen::MatrixXd e, v, s, u;  // rows: samples; columns: channels
};

constexpr double kDt = 1e-4;

Flight fly(const Case& c, double t_final, const std::string& law = "constant_rate") {
  const LinearPlant plant(c.A, c.B, c.states);
  const LinearModel model = plant.linear_model();
  ParameterSet dp;
  dp.set("beta", Eigen::VectorXd(c.beta));
  dp.set("p", static_cast<double>(c.p));
  dp.set("q", static_cast<double>(c.q));
  if (!c.positions.empty()) dp.set("positions", c.positions);
  const auto designer =
      find_component(surface_designers(), c.designer, "designer").build(dp, model);
  ParameterSet lp;
  lp.set("k", Eigen::VectorXd(c.k));
  const ReachingLawComponent& component = find_component(reaching_laws(), law, "law");
  const Eigen::Index m = model.num_inputs();
  const auto reaching = component.build(lp, m);
  Flight f;
  f.design = design_controller(model, *designer, *reaching, {});
  const TerminalSurface& ts = *f.design.surface.terminal;
  // σ = Y⁻¹ s_T with Y⁻¹ = G B (H A B)⁻¹: diagonal here, so the channels reach independently.
  const Eigen::MatrixXd Yinv = f.design.surface.G * c.B * (ts.H * c.A * c.B).inverse();
  EXPECT_LT((Yinv - Eigen::MatrixXd(Yinv.diagonal().asDiagonal())).norm(), 1e-12);
  auto controller = make_terminal_controller(
      sliding_mode_gains(f.design), model, ts, f.design.Phi, component.build(lp, m),
      find_component(smoothings(), "none", "smoothing").build({}));
  SimulationOptions o;
  o.t_final = t_final;
  o.dt = kDt;
  o.x0 = c.x0;
  const SimulationResult r = simulate(plant, *controller, {}, o);
  EXPECT_TRUE(r.completed()) << r.message;
  const auto& d = r.trajectory.data;
  const Eigen::Index n = model.num_states();
  f.t = d.col(0);
  const Eigen::MatrixXd x = d.middleCols(1, n);
  f.e = x * ts.H.transpose();
  f.v = x * (ts.H * c.A).transpose();
  f.u = d.middleCols(1 + n, m);
  f.s = d.middleCols(1 + n + m, m);
  return f;
}

// The first logged time at which channel i's s has left the sign it started with.
double reaching_time(const Flight& f, Eigen::Index i) {
  const double start = f.s(0, i);
  for (Eigen::Index k = 1; k < f.t.size(); ++k) {
    if (f.s(k, i) * start <= 0.0) return f.t(k);
  }
  ADD_FAILURE() << "channel " << i << " never reached s = 0";
  return 0.0;
}

// The first logged time after `from` at which |e_i| ≤ level.
double time_to(const Flight& f, Eigen::Index i, double from, double level) {
  for (Eigen::Index k = 0; k < f.t.size(); ++k) {
    if (f.t(k) >= from && std::abs(f.e(k, i)) <= level) return f.t(k);
  }
  ADD_FAILURE() << "channel " << i << " never reached |e| <= " << level;
  return 0.0;
}

Eigen::Index index_at(const Flight& f, double t) {
  Eigen::Index k = 0;
  while (k + 1 < f.t.size() && f.t(k) < t - 0.5 * kDt) ++k;
  return k;
}

// On s = 0, ė = −c sig(e)^a with a = q/p and c = β (terminal) or β^(q/p) (nonsingular): from
// e0 to |e| = e1 it takes (|e0|^(1−a) − e1^(1−a)) / (c (1 − a)).
double sliding_time(const Case& c, Eigen::Index i, double e0, double e1) {
  const double a = static_cast<double>(c.q) / c.p;
  const double rate = c.designer == "terminal" ? c.beta(i) : std::pow(c.beta(i), a);
  return (std::pow(std::abs(e0), 1.0 - a) - std::pow(e1, 1.0 - a)) / (rate * (1.0 - a));
}

// The nonsingular surface's reaching phase on ẍ = b u, integrated independently with RK4 at
// 1e-6: the law gives v̇ = −β (q/p) sig(v)^(2 − p/q) − k sgn s(0) until s = β e + sig(v)^(p/q)
// changes sign (G B = ±b here, so the switching term is worth k in v̇).
double nonsingular_reaching_time(const Case& c, double e, double v) {
  const double g = static_cast<double>(c.p) / c.q, beta = c.beta(0), k = c.k(0);
  const auto s = [&](double e_, double v_) { return beta * e_ + sig(v_, g); };
  const double sign = s(e, v) > 0.0 ? 1.0 : -1.0;
  const auto f = [&](double v_) { return -beta / g * sig(v_, 2.0 - g) - k * sign; };
  const double h = 1e-6;
  double t = 0.0;
  while (s(e, v) * sign > 0.0 && t < 100.0) {
    const double k1e = v, k1v = f(v);
    const double k2e = v + 0.5 * h * k1v, k2v = f(v + 0.5 * h * k1v);
    const double k3e = v + 0.5 * h * k2v, k3v = f(v + 0.5 * h * k2v);
    const double k4e = v + h * k3v, k4v = f(v + h * k3v);
    e += h / 6.0 * (k1e + 2.0 * k2e + 2.0 * k3e + k4e);
    v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    t += h;
  }
  return t;
}

Eigen::MatrixXd M(std::initializer_list<std::initializer_list<double>> rows) {
  return Eigen::MatrixXd(rows);
}

Eigen::VectorXd V(std::initializer_list<double> entries) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(entries.size()));
  Eigen::Index i = 0;
  for (double x : entries) v(i++) = x;
  return v;
}

// ẍ = b u.
Case double_integrator(const std::string& designer, double b, double beta, int p, int q, double k,
                       double e0, double v0) {
  return {designer,
          M({{0.0, 1.0}, {0.0, 0.0}}),
          M({{0.0}, {b}}),
          {"x", "v"},
          {},
          V({beta}),
          p,
          q,
          V({k}),
          V({e0, v0})};
}

// Two coupled axes: positions q1, q2 and rates w1, w2; B drives the rates, coupled.
Case two_axes(const std::string& designer) {
  return {designer,
          M({{0.0, 0.0, 1.0, 0.0},
             {0.0, 0.0, 0.0, 1.0},
             {-1.0, 0.5, -0.2, 0.0},
             {0.3, -2.0, 0.0, -0.1}}),
          M({{0.0, 0.0}, {0.0, 0.0}, {1.0, 0.2}, {0.0, 1.5}}),
          {"q1", "q2", "w1", "w2"},
          {},
          V({2.0, 1.5}),
          7,
          5,
          V({1.0, 2.0}),
          V({0.8, -0.6, 0.3, 0.4})};
}

// A position with a third, stable state it drives (ż = x − 2 z): zero dynamics at −2.
Case with_zero_dynamics(const std::string& designer) {
  return {designer,
          M({{0.0, 1.0, 0.0}, {0.0, -0.5, 0.0}, {1.0, 0.0, -2.0}}),
          M({{0.0}, {2.0}, {0.0}}),
          {"x", "v", "z"},
          {"x"},
          V({1.5}),
          5,
          3,
          V({1.5}),
          V({-1.0, 0.5, 0.2})};
}

// The terminal surface's ṡ = −k sgn s gives t_r = |s(0)| / k in every channel; then
// ė = −β sig(e)^(q/p) takes e from e(t_r) to 1e-3 |e(t_r)| in its closed-form time.
// (s is logged in the scale of the linear-equivalent G, σ = Y⁻¹ s_T, and ṡ = −k sgn s holds
// for σ; Y is diagonal on these plants, so each channel slides once its own σ has reached.)
void check_terminal(const Case& c, double t_final) {
  const Flight f = fly(c, t_final);
  for (Eigen::Index i = 0; i < c.beta.size(); ++i) {
    const double s0 = f.s(0, i);
    const double tr = reaching_time(f, i);
    EXPECT_NEAR(tr, std::abs(s0) / c.k(i), 0.01 * std::abs(s0) / c.k(i)) << "channel " << i;
    const double er = f.e(index_at(f, tr), i);
    const double level = 1e-3 * std::abs(er);
    const double ts = sliding_time(c, i, er, level);
    EXPECT_NEAR(time_to(f, i, tr, level) - tr, ts, 0.01 * ts) << "channel " << i;
  }
}

TEST(TerminalSurface, ReachingAndConvergenceTimesAreTheClosedForms) {
  check_terminal(double_integrator("terminal", 1.0, 2.0, 5, 3, 1.0, 1.0, 0.0), 4.0);
  check_terminal(double_integrator("terminal", 3.0, 1.0, 7, 5, 2.0, -0.5, 1.0), 4.0);
  check_terminal(double_integrator("terminal", 0.5, 3.0, 9, 7, 1.0, 2.0, -1.0), 8.0);
  check_terminal(two_axes("terminal"), 4.0);
  check_terminal(with_zero_dynamics("terminal"), 4.0);
}

// The nonsingular surface: its reaching against the independent loop, its sliding motion
// ė = −β^(q/p) sig(e)^(q/p) against the closed form.
void check_nonsingular(const Case& c, double t_final, bool independent_reaching) {
  const Flight f = fly(c, t_final);
  for (Eigen::Index i = 0; i < c.beta.size(); ++i) {
    const double tr = reaching_time(f, i);
    if (independent_reaching) {
      const double expected = nonsingular_reaching_time(c, c.x0(0), c.x0(1));
      EXPECT_NEAR(tr, expected, 0.01 * expected);
    }
    const double er = f.e(index_at(f, tr), i);
    const double level = 1e-3 * std::abs(er);
    const double ts = sliding_time(c, i, er, level);
    EXPECT_NEAR(time_to(f, i, tr, level) - tr, ts, 0.01 * ts) << "channel " << i;
  }
}

TEST(NonsingularTerminalSurface, ReachingAndConvergenceTimesAreTheirReferences) {
  check_nonsingular(double_integrator("nonsingular_terminal", 1.0, 2.0, 5, 3, 1.0, 1.0, 0.0), 6.0,
                    true);
  check_nonsingular(double_integrator("nonsingular_terminal", 2.0, 1.0, 7, 5, 2.0, -0.5, 1.0), 6.0,
                    true);
  check_nonsingular(double_integrator("nonsingular_terminal", 1.0, 1.0, 9, 5, 1.5, 2.0, -1.0), 10.0,
                    true);
  check_nonsingular(two_axes("nonsingular_terminal"), 6.0, false);
  check_nonsingular(with_zero_dynamics("nonsingular_terminal"), 6.0, false);
}

// From e = 0 with v ≠ 0 the terminal surface's |e|^(q/p − 1) v is at its largest; the
// nonsingular surface's control is bounded by β (q/p) |v|^(2 − p/q) + k on ẍ = u.
TEST(NonsingularTerminalSurface, TheControlStaysBoundedWhereTheTerminalOneDoesNot) {
  const Flight plain = fly(double_integrator("terminal", 1.0, 2.0, 5, 3, 1.0, 0.0, 1.0), 0.5);
  const Flight ntsm =
      fly(double_integrator("nonsingular_terminal", 1.0, 2.0, 5, 3, 1.0, 0.0, 1.0), 0.5);
  const double bound = 2.0 * 0.6 * std::pow(ntsm.v.cwiseAbs().maxCoeff(), 2.0 - 5.0 / 3.0) + 1.0;
  EXPECT_LE(ntsm.u.cwiseAbs().maxCoeff(), bound * (1.0 + 1e-9));
  EXPECT_GT(plain.u.cwiseAbs().maxCoeff(), 1e3 * bound);
}

// The design chain's linear terms are of the linear-equivalent surface v + β e = 0: sliding
// poles −β and the zero dynamics, and G B = B2.
TEST(TerminalDesigner, TheLinearEquivalentSurfaceHasPolesMinusBetaAndTheZeroDynamics) {
  const Case c = with_zero_dynamics("nonsingular_terminal");
  const Flight f = fly(c, 0.01);
  const Eigen::VectorXcd& poles = f.design.surface.sliding_poles;
  ASSERT_EQ(poles.size(), 2);
  EXPECT_NEAR(poles(0).real(), -2.0, 1e-12);  // ż = x − 2 z with x held at zero
  EXPECT_NEAR(poles(1).real(), -1.5, 1e-12);  // −β
  const Eigen::MatrixXd GB = f.design.surface.G * c.B;
  EXPECT_NEAR(std::abs(GB(0, 0)), std::abs(f.design.regular_form.B2(0, 0)), 1e-12);
}

// At p = q the terminal kind is the linear controller u = L x̃ + F r̃ + W ψ(G (x̃ − X_ss r̃)):
// the same u and s at random states and commands, with a tracked output.
TEST(TerminalController, AtPEqualQItIsTheLinearController) {
  for (const Case& c : {two_axes("terminal"), with_zero_dynamics("terminal")}) {
    const LinearPlant plant(c.A, c.B, c.states);
    const LinearModel model = plant.linear_model();
    ParameterSet dp;
    dp.set("beta", Eigen::VectorXd(c.beta));
    if (!c.positions.empty()) dp.set("positions", c.positions);
    const auto designer =
        find_component(surface_designers(), "terminal", "designer").build(dp, model);
    const Eigen::Index m = model.num_inputs();
    const ReachingLawComponent& law = find_component(reaching_laws(), "exponential", "law");
    const ParameterSet lp = parameter_set({{"k", 0.7}, {"q", 3.0}});
    DesignOptions options;
    options.tracked_outputs = {c.states.front()};
    const Design d = design_controller(model, *designer, *law.build(lp, m), options);
    TerminalSurface linear = *d.surface.terminal;
    linear.p = linear.q = 1;
    const SmoothingComponent& tanh = find_component(smoothings(), "tanh", "smoothing");
    const ParameterSet sp = parameter_set({{"delta", 0.3}});
    auto terminal = make_terminal_controller(sliding_mode_gains(d), model, linear, d.Phi,
                                             law.build(lp, m), tanh.build(sp));
    auto reference = make_sliding_mode_controller(sliding_mode_gains(d), law.build(lp, m),
                                                  tanh.build(sp), NonlinearOn::kError);
    Eigen::VectorXd u1(m), u2(m), s1(m), s2(m);
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd x = Eigen::VectorXd::Random(model.num_states());
      const Eigen::VectorXd r = Eigen::VectorXd::Random(1);
      terminal->sample(x, r, 1e-3, u1, s1);
      reference->sample(x, r, 1e-3, u2, s2);
      EXPECT_LT((s1 - s2).norm(), 1e-12 * (1.0 + s2.norm()));
      EXPECT_LT((u1 - u2).norm(), 1e-11 * (1.0 + u2.norm()))
          << u1.transpose() << " vs " << u2.transpose();
    }
  }
}

ParameterSet params(std::initializer_list<std::pair<std::string, ParameterValue>> values) {
  return parameter_set(values);
}

void expect_refused(const std::string& designer, const ParameterSet& p, const Case& c,
                    const std::string& parameter, const std::string& words) {
  const LinearPlant plant(c.A, c.B, c.states);
  try {
    (void)find_component(surface_designers(), designer, "designer").build(p, plant.linear_model());
    ADD_FAILURE() << "accepted: " << parameter;
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.component(), designer);
    EXPECT_EQ(e.parameter(), parameter);
    EXPECT_THAT(e.what(), HasSubstr(words));
  }
}

TEST(TerminalDesigner, EachBadParameterIsRefusedByName) {
  const Case di = double_integrator("terminal", 1.0, 1.0, 5, 3, 1.0, 1.0, 0.0);
  expect_refused("terminal", params({{"beta", -1.0}}), di, "beta", "> 0");
  expect_refused("terminal", params({{"p", 2.5}}), di, "p", "positive integer");
  expect_refused("terminal", params({{"q", 0.0}}), di, "q", "positive integer");
  expect_refused("terminal", params({{"p", 5.0}, {"q", 2.0}}), di, "q", "(1/2, 1)");
  expect_refused("terminal", params({{"p", 3.0}, {"q", 5.0}}), di, "q", "(1/2, 1)");
  expect_refused("nonsingular_terminal", params({{"p", 3.0}, {"q", 3.0}}), di, "p", "(1, 2)");
  expect_refused("nonsingular_terminal", params({{"p", 7.0}, {"q", 3.0}}), di, "p", "(1, 2)");
  expect_refused("terminal", params({{"positions", std::vector<std::string>{"xx"}}}), di,
                 "positions", "did you mean 'x'");
  expect_refused("terminal", params({{"positions", std::vector<std::string>{"v"}}}), di,
                 "positions", "relative degree one");
  // Two unactuated states for one input: the default cannot choose.
  expect_refused("terminal", {}, with_zero_dynamics("terminal"), "positions",
                 "one position state per input (1); the default, the states the inputs do not act "
                 "on, gives 2 [x, z]");
  // z has relative degree three (H A B = 0).
  expect_refused("terminal", params({{"positions", std::vector<std::string>{"z"}}}),
                 with_zero_dynamics("terminal"), "positions", "H A B is singular");
}

TEST(TerminalDesigner, UnstableZeroDynamicsAreADesignError) {
  Case c = with_zero_dynamics("terminal");
  c.A(2, 2) = 2.0;  // ż = x + 2 z
  const LinearPlant plant(c.A, c.B, c.states);
  const auto designer = find_component(surface_designers(), "terminal", "designer")
                            .build(params({{"positions", c.positions}}), plant.linear_model());
  try {
    (void)designer->design(linalg::regular_form(c.A, c.B));
    ADD_FAILURE() << "unstable zero dynamics accepted";
  } catch (const DesignError& e) {
    EXPECT_EQ(e.stage(), DesignError::Stage::kSurface);
    EXPECT_THAT(e.what(), HasSubstr("zero dynamics"));
  }
}

}  // namespace terminal_test
}  // namespace
}  // namespace smc
