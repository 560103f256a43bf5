// Tests of gain scheduling: make_scheduled_controller interpolates every gain and offset
// linearly in σ between two design points and holds the nearest outside, one point is the
// unscheduled controller bit for bit, and the refusals; normalize_surface_signs makes the
// surface's signs canonical without changing what the controller does; schedule_warnings names
// sign flips of G and crossing sliding poles.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/controller.h>
#include <smc/core/design.h>
#include <smc/core/gain_schedule.h>
#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <smc/designers/pole_placement.h>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace smc {
namespace {
namespace gain_schedule_test {

using ::testing::HasSubstr;

constexpr double kRate = 0.7;   // constant_rate k
constexpr double kWidth = 4.0;  // saturation φ: wide enough that sat(s / φ) is linear here

// Two design points of a 2-state, 1-input, 1-command controller, every gain and offset distinct.
SlidingModeGains point1() {
  SlidingModeGains g;
  g.L = Eigen::MatrixXd{{-1.5, -0.25}};
  g.F = Eigen::MatrixXd{{0.75}};
  g.G = Eigen::MatrixXd{{1.0, 0.5}};
  g.W = Eigen::MatrixXd{{2.0}};
  g.X_ss = Eigen::MatrixXd{{1.0}, {0.125}};
  g.x_op = Eigen::Vector2d(0.5, -0.25);
  g.u_op = Eigen::VectorXd::Constant(1, 0.3);
  g.r_op = Eigen::VectorXd::Constant(1, 0.5);
  return g;
}

SlidingModeGains point2() {
  SlidingModeGains g;
  g.L = Eigen::MatrixXd{{-3.0, -1.75}};
  g.F = Eigen::MatrixXd{{1.25}};
  g.G = Eigen::MatrixXd{{0.5, 1.5}};
  g.W = Eigen::MatrixXd{{0.5}};
  g.X_ss = Eigen::MatrixXd{{0.75}, {-0.5}};
  g.x_op = Eigen::Vector2d(1.5, 0.75);
  g.u_op = Eigen::VectorXd::Constant(1, -0.6);
  g.r_op = Eigen::VectorXd::Constant(1, 1.5);
  return g;
}

GainSchedule two_points(ScheduleOn on = ScheduleOn::kState) {
  GainSchedule s;
  s.on = on;
  s.state = 0;
  s.sigma = {1.0, 3.0};
  s.gains = {point1(), point2()};
  return s;
}

std::unique_ptr<ReachingLaw> law() {
  return make_constant_rate_reaching(Eigen::VectorXd::Constant(1, kRate));
}

std::unique_ptr<Controller> scheduled(GainSchedule s, NonlinearOn on = NonlinearOn::kError) {
  return make_scheduled_controller(std::move(s), law(), make_saturation(kWidth), on);
}

std::unique_ptr<Controller> single(SlidingModeGains g, NonlinearOn on = NonlinearOn::kError) {
  return make_sliding_mode_controller(std::move(g), law(), make_saturation(kWidth), on);
}

struct Output {
  Eigen::VectorXd u, s;
};

Output sample(Controller& c, const Eigen::VectorXd& x, const Eigen::VectorXd& r) {
  Output o{Eigen::VectorXd::Zero(c.num_inputs()), Eigen::VectorXd::Zero(c.num_sliding())};
  c.sample(x, r, 0.01, o.u, o.s);
  return o;
}

// The law by hand, independent of the controller: u = u_op + L x̃ + F r̃ + W ψ(s),
// s = G (x̃ − X_ss r̃), ψ = −k sat(s / φ), with every gain the mean of the two points'.
Output by_hand_halfway(const Eigen::VectorXd& x, const Eigen::VectorXd& r) {
  const SlidingModeGains a = point1();
  const SlidingModeGains b = point2();
  const auto mean = [](const Eigen::MatrixXd& p, const Eigen::MatrixXd& q) -> Eigen::MatrixXd {
    return 0.5 * (p + q);
  };
  const Eigen::MatrixXd L = mean(a.L, b.L), F = mean(a.F, b.F), G = mean(a.G, b.G),
                        W = mean(a.W, b.W), X_ss = mean(a.X_ss, b.X_ss);
  const Eigen::VectorXd x_op = mean(a.x_op, b.x_op), u_op = mean(a.u_op, b.u_op),
                        r_op = mean(a.r_op, b.r_op);
  const Eigen::VectorXd xt = x - x_op;
  const Eigen::VectorXd rt = r - r_op;
  Output o;
  o.s = G * (xt - X_ss * rt);
  Eigen::VectorXd psi(o.s.size());
  for (Eigen::Index i = 0; i < psi.size(); ++i) {
    psi(i) = -kRate * std::clamp(o.s(i) / kWidth, -1.0, 1.0);
  }
  o.u = u_op + L * xt + F * rt + W * psi;
  return o;
}

TEST(GainSchedule, HalfwayBetweenTwoPointsEveryGainAndOffsetIsTheMean) {
  auto c = scheduled(two_points());
  const Eigen::VectorXd r = Eigen::VectorXd::Constant(1, 0.9);
  for (const double x1 : {-0.4, 0.3, 2.5}) {
    const Eigen::Vector2d x(2.0, x1);
    const Output got = sample(*c, x, r);
    const Output want = by_hand_halfway(x, r);
    // The nonlinear term must be active and unsaturated for this to test W and ψ.
    ASSERT_LT(std::abs(want.s(0)), kWidth);
    ASSERT_GT(std::abs(want.s(0)), 1e-3);
    EXPECT_NEAR(got.s(0), want.s(0), 1e-14) << "x = " << x.transpose();
    EXPECT_NEAR(got.u(0), want.u(0), 1e-14) << "x = " << x.transpose();
  }
}

TEST(GainSchedule, OutsideTheRangeTheNearestPointIsHeldBitForBit) {
  auto c = scheduled(two_points());
  auto first = single(point1());
  auto second = single(point2());
  const Eigen::VectorXd r = Eigen::VectorXd::Constant(1, -0.35);
  for (const double x0 : {0.0, 1.0, -7.0}) {
    const Eigen::Vector2d x(x0, 0.4);
    const Output got = sample(*c, x, r);
    const Output want = sample(*first, x, r);
    EXPECT_EQ(got.u, want.u) << "x(0) = " << x0;
    EXPECT_EQ(got.s, want.s) << "x(0) = " << x0;
  }
  for (const double x0 : {5.0, 3.0, 1e9}) {
    const Eigen::Vector2d x(x0, 0.4);
    const Output got = sample(*c, x, r);
    const Output want = sample(*second, x, r);
    EXPECT_EQ(got.u, want.u) << "x(0) = " << x0;
    EXPECT_EQ(got.s, want.s) << "x(0) = " << x0;
  }
}

TEST(GainSchedule, OnTheReferenceTheCommandIsSigma) {
  auto c = scheduled(two_points(ScheduleOn::kReference));
  auto first = single(point1());
  auto second = single(point2());
  // x(0) = 2 would be halfway on the state; here only r(0) counts.
  const Eigen::Vector2d x(2.0, -0.3);
  const Eigen::VectorXd r_mid = Eigen::VectorXd::Constant(1, 2.0);
  const Output got = sample(*c, x, r_mid);
  const Output want = by_hand_halfway(x, r_mid);
  EXPECT_NEAR(got.u(0), want.u(0), 1e-14);
  EXPECT_NEAR(got.s(0), want.s(0), 1e-14);
  const Eigen::VectorXd r_low = Eigen::VectorXd::Constant(1, 0.0);
  EXPECT_EQ(sample(*c, x, r_low).u, sample(*first, x, r_low).u);
  const Eigen::VectorXd r_high = Eigen::VectorXd::Constant(1, 5.0);
  EXPECT_EQ(sample(*c, x, r_high).u, sample(*second, x, r_high).u);
}

TEST(GainSchedule, OnePointIsTheUnscheduledControllerBitForBitWithTheLawsState) {
  const Eigen::VectorXd k1 = Eigen::VectorXd::Constant(1, 1.3);
  const Eigen::VectorXd k2 = Eigen::VectorXd::Constant(1, 0.9);
  for (const NonlinearOn on : {NonlinearOn::kState, NonlinearOn::kError}) {
    GainSchedule one;
    one.sigma = {0.25};
    one.gains = {point2()};
    auto c =
        make_scheduled_controller(one, make_super_twisting_reaching(k1, k2), make_tanh(0.2), on);
    auto ref = make_sliding_mode_controller(point2(), make_super_twisting_reaching(k1, k2),
                                            make_tanh(0.2), on);
    std::mt19937 gen(7);
    std::normal_distribution<double> n01;
    for (int run = 0; run < 2; ++run) {
      for (int k = 0; k < 200; ++k) {
        const Eigen::Vector2d x(3.0 * n01(gen), n01(gen));
        const Eigen::VectorXd r = Eigen::VectorXd::Constant(1, n01(gen));
        const double Ts = 0.001 * (1 + k % 5);
        Eigen::VectorXd u1(1), s1(1), u2(1), s2(1);
        c->sample(x, r, Ts, u1, s1);
        ref->sample(x, r, Ts, u2, s2);
        ASSERT_EQ(u1, u2) << "run " << run << ", sample " << k;
        ASSERT_EQ(s1, s2) << "run " << run << ", sample " << k;
      }
      c->reset();
      ref->reset();
    }
  }
}

std::string refusal(GainSchedule s, NonlinearOn on = NonlinearOn::kError) {
  try {
    (void)scheduled(std::move(s), on);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InvalidArgument";
  return {};
}

TEST(GainSchedule, Refusals) {
  {
    GainSchedule s = two_points();
    s.sigma = {3.0, 1.0};
    EXPECT_THAT(refusal(s), HasSubstr("increasing"));
    s.sigma = {1.0, 1.0};
    EXPECT_THAT(refusal(s), HasSubstr("increasing"));
    s.sigma = {1.0, std::nan("")};
    EXPECT_THAT(refusal(s), HasSubstr("finite"));
  }
  {
    GainSchedule s = two_points();
    s.sigma = {1.0, 2.0, 3.0};  // one σ too many
    (void)refusal(s);
    s.sigma.clear();
    s.gains.clear();  // no points
    (void)refusal(s);
  }
  {
    GainSchedule s = two_points();
    s.gains[1].L = Eigen::MatrixXd{{-3.0, -1.75, 0.5}};  // a third state
    (void)refusal(s);
    s = two_points();
    s.gains[1].X_ss = Eigen::MatrixXd{{0.75, 1.0}, {-0.5, 1.0}};  // two commands
    (void)refusal(s);
    s = two_points();
    s.gains[1].x_op = Eigen::VectorXd::Constant(3, 1.0);
    (void)refusal(s);
    s = two_points();
    s.gains[1].F = Eigen::MatrixXd::Zero(1, 0);  // no command at the second point
    (void)refusal(s);
  }
  {
    GainSchedule s = two_points();
    s.state = 2;
    EXPECT_THAT(refusal(s), HasSubstr("index 2"));
    s.state = -1;
    (void)refusal(s);
  }
  {
    GainSchedule s = two_points(ScheduleOn::kReference);
    for (SlidingModeGains& g : s.gains) {
      g.F = Eigen::MatrixXd::Zero(1, 0);
      g.X_ss = Eigen::MatrixXd::Zero(2, 0);
      g.r_op.resize(0);
    }
    EXPECT_THAT(refusal(s), HasSubstr("command"));
    // The same schedule on a state is fine.
    s.on = ScheduleOn::kState;
    EXPECT_NO_THROW((void)scheduled(s));
  }
}

// A 4-state, 2-input model with a surface from pole placement and a law with diagonal Φ.
Design small_design() {
  LinearModel model;
  model.A = Eigen::MatrixXd{
      {0.0, 1.0, 0.0, 0.0}, {-2.0, -0.5, 0.3, 0.0}, {0.0, 0.0, 0.0, 1.0}, {0.4, 0.0, -1.0, -0.2}};
  model.B = Eigen::MatrixXd{{0.0, 0.0}, {1.0, 0.2}, {0.0, 0.0}, {-0.3, 1.5}};
  model.state_names = {"a", "a_dot", "b", "b_dot"};
  model.input_names = {"u1", "u2"};
  const PolePlacementDesigner designer(Eigen::Vector2cd(-1.0, -2.0));
  return design_controller(
      model, designer,
      *make_exponential_reaching(Eigen::Vector2d(0.5, 0.8), Eigen::Vector2d(3.0, 4.0)), {});
}

TEST(NormalizeSurfaceSigns, RestoresPositiveDiagonalOfGBAndTheControllerIsUnchanged) {
  const Design original = small_design();
  for (Eigen::Index row = 0; row < 2; ++row) {
    Design flipped = original;
    flipped.surface.G.row(row) *= -1.0;
    const std::vector<Eigen::Index> left = normalize_surface_signs(flipped);
    EXPECT_TRUE(left.empty());
    const Eigen::MatrixXd GB = flipped.surface.G * flipped.model.B;
    for (Eigen::Index i = 0; i < GB.rows(); ++i) EXPECT_GT(GB(i, i), 0.0) << "row " << i;
    // Each row is ± the original's; L is untouched.
    for (Eigen::Index i = 0; i < GB.rows(); ++i) {
      const double d = std::min((flipped.surface.G.row(i) - original.surface.G.row(i)).norm(),
                                (flipped.surface.G.row(i) + original.surface.G.row(i)).norm());
      EXPECT_EQ(d, 0.0);
    }
    EXPECT_EQ(flipped.L, original.L);

    const auto make = [](const Design& d) {
      return make_sliding_mode_controller(
          sliding_mode_gains(d),
          make_exponential_reaching(Eigen::Vector2d(0.5, 0.8), Eigen::Vector2d(3.0, 4.0)),
          make_saturation(0.3), NonlinearOn::kState);
    };
    auto a = make(original);
    auto b = make(flipped);
    std::mt19937 gen(11 + static_cast<unsigned>(row));
    std::normal_distribution<double> n01;
    const Eigen::VectorXd r(0);
    for (int k = 0; k < 50; ++k) {
      Eigen::Vector4d x;
      for (Eigen::Index i = 0; i < 4; ++i) x(i) = (k % 2 == 0 ? 0.05 : 2.0) * n01(gen);
      Eigen::VectorXd ua(2), sa(2), ub(2), sb(2);
      a->sample(x, r, 0.01, ua, sa);
      b->sample(x, r, 0.01, ub, sb);
      EXPECT_LE((ua - ub).norm(), 1e-12 * (1.0 + ua.norm())) << "x = " << x.transpose();
      EXPECT_LE((sa.cwiseAbs() - sb.cwiseAbs()).norm(), 1e-12 * (1.0 + sa.norm()));
    }
  }
}

TEST(NormalizeSurfaceSigns, AnAlreadyCanonicalDesignIsUnchanged) {
  Design d = small_design();
  (void)normalize_surface_signs(d);
  const Design once = d;
  EXPECT_TRUE(normalize_surface_signs(d).empty());
  EXPECT_EQ(d.surface.G, once.surface.G);
}

// A design point with only the fields schedule_warnings reads.
ScheduledDesign point(double sigma, const Eigen::MatrixXd& G, const Eigen::VectorXcd& poles) {
  ScheduledDesign p;
  p.sigma = sigma;
  const Eigen::Index n = G.cols();
  p.design.model.A = -Eigen::MatrixXd::Identity(n, n);
  p.design.model.B = Eigen::MatrixXd::Zero(n, 1);
  p.design.model.B(n - 1, 0) = 1.0;
  p.design.L = Eigen::MatrixXd::Zero(1, n);  // A + B L = −I at both points and halfway
  p.design.surface.G = G;
  p.design.surface.sliding_poles = poles;
  return p;
}

TEST(ScheduleWarnings, ARowOfGThatChangesSignIsNamed) {
  const Eigen::VectorXcd poles = Eigen::VectorXcd::Constant(1, -1.0);
  const std::vector<ScheduledDesign> points = {point(0.01, Eigen::MatrixXd{{1.0, 0.2}}, poles),
                                               point(0.02, Eigen::MatrixXd{{-0.9, -0.3}}, poles)};
  const std::vector<std::string> w = schedule_warnings(points, "gap");
  ASSERT_EQ(w.size(), 1u) << ::testing::PrintToString(w);
  EXPECT_THAT(w[0], HasSubstr("changes sign"));
  EXPECT_THAT(w[0], HasSubstr("row 1"));
  EXPECT_THAT(w[0], HasSubstr("gap = 0.01"));
  EXPECT_THAT(w[0], HasSubstr("0.02"));
  // The same rows with one sign: nothing to say.
  const std::vector<ScheduledDesign> same = {point(0.01, Eigen::MatrixXd{{1.0, 0.2}}, poles),
                                             point(0.02, Eigen::MatrixXd{{0.9, 0.3}}, poles)};
  EXPECT_TRUE(schedule_warnings(same, "gap").empty())
      << ::testing::PrintToString(schedule_warnings(same, "gap"));
}

TEST(ScheduleWarnings, SlidingPolesThatCrossAreNamed) {
  const Eigen::MatrixXd G{{0.5, 1.0, 2.0}};
  // Matched to their nearest neighbours, -2 stays near -2.1 while -3 moves to -0.5, past it.
  {
    const std::vector<ScheduledDesign> points = {point(1.0, G, Eigen::Vector2cd(-3.0, -2.0)),
                                                 point(2.0, G, Eigen::Vector2cd(-2.1, -0.5))};
    const std::vector<std::string> w = schedule_warnings(points, "v");
    ASSERT_EQ(w.size(), 1u) << ::testing::PrintToString(w);
    EXPECT_THAT(w[0], HasSubstr("cross"));
  }
  // A real pair that turns complex.
  {
    const std::vector<ScheduledDesign> points = {
        point(1.0, G, Eigen::Vector2cd(-2.0, -1.0)),
        point(2.0, G,
              Eigen::Vector2cd(std::complex<double>(-1.5, 0.5), std::complex<double>(-1.5, -0.5)))};
    const std::vector<std::string> w = schedule_warnings(points, "v");
    ASSERT_EQ(w.size(), 1u) << ::testing::PrintToString(w);
    EXPECT_THAT(w[0], HasSubstr("cross"));
  }
  // Poles that move without passing each other (the slow one -1 to -0.5, the fast -5 to -6).
  {
    const std::vector<ScheduledDesign> points = {point(1.0, G, Eigen::Vector2cd(-5.0, -1.0)),
                                                 point(2.0, G, Eigen::Vector2cd(-6.0, -0.5))};
    EXPECT_TRUE(schedule_warnings(points, "v").empty())
        << ::testing::PrintToString(schedule_warnings(points, "v"));
  }
}

TEST(ScheduleWarnings, GainsHalfwayThatStabilizeNeitherNeighbourAreNamed) {
  // A double integrator whose input changes sign between the points: each design is stable on
  // its own model (s^2 + s + 1), but the mean of the two gains is zero.
  const Eigen::VectorXcd poles = Eigen::VectorXcd::Constant(1, -1.0);
  ScheduledDesign a = point(1.0, Eigen::MatrixXd{{1.0, 1.0}}, poles);
  ScheduledDesign b = point(2.0, Eigen::MatrixXd{{1.0, 1.0}}, poles);
  for (ScheduledDesign* p : {&a, &b}) p->design.model.A = Eigen::MatrixXd{{0.0, 1.0}, {0.0, 0.0}};
  a.design.model.B = Eigen::MatrixXd{{0.0}, {1.0}};
  b.design.model.B = Eigen::MatrixXd{{0.0}, {-1.0}};
  a.design.L = Eigen::MatrixXd{{-1.0, -1.0}};
  b.design.L = Eigen::MatrixXd{{1.0, 1.0}};
  const std::vector<std::string> w = schedule_warnings({a, b}, "v");
  ASSERT_EQ(w.size(), 2u) << ::testing::PrintToString(w);  // One per neighbour's model.
  EXPECT_THAT(w[0], HasSubstr("halfway do not stabilize the model at v = 1"));
  EXPECT_THAT(w[1], HasSubstr("at v = 2"));
  // Gains that agree halfway: nothing to say.
  b.design.model.B = a.design.model.B;
  b.design.L = a.design.L;
  EXPECT_TRUE(schedule_warnings({a, b}, "v").empty())
      << ::testing::PrintToString(schedule_warnings({a, b}, "v"));
}

}  // namespace gain_schedule_test
}  // namespace
}  // namespace smc
