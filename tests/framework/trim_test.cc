// Trim points against closed forms, and the refusals.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/trim.h>
#include <support/flexible_arm.h>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace smc {
namespace {
namespace trim_test {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kMass = 0.068;    // kg
constexpr double kCoil = 3.27e-5;  // N m²/A²
constexpr double kG = 9.81;
const double kPi = std::acos(-1.0);

// Magnetic levitation: ẍ = g − (k/m)(i/x)², gap x > 0 (the plant throws otherwise).
class Maglev final : public Plant {
 public:
  explicit Maglev(double i_max = std::numeric_limits<double>::infinity()) : i_max_(i_max) {}
  mutable int outside = 0;  // Calls with gap <= 0 (the tests are single-threaded).

 protected:
  PlantInfo do_info() const override {
    PlantInfo info{"maglev", "1", "", {"gap", "v"}, {"m", "m/s"}, {"i"}, {"A"}, {}, {}};
    if (std::isfinite(i_max_)) {
      info.input_min = {-i_max_};
      info.input_max = {i_max_};
    }
    return info;
  }
  OperatingPoint do_operating_point() const override {
    return {Eigen::Vector2d(0.01, 0.0), Eigen::VectorXd::Constant(1, 1.0)};
  }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    if (x(0) <= 0.0) {
      ++outside;
      throw std::domain_error("the ball touches the magnet (gap <= 0)");
    }
    const double r = u(0) / x(0);
    dx(0) = x(1);
    dx(1) = kG - kCoil / kMass * r * r;
  }

 private:
  double i_max_;
};

// Cart-pole, θ from upright; f does not depend on the cart position x. Equilibria: θ̇ = ẋ = 0,
// F = 0, θ ∈ {0, π} (mod 2π).
class CartPole final : public Plant {
 protected:
  PlantInfo do_info() const override {
    return {"cart_pole", "1", "", {"x", "x_dot", "theta", "theta_dot"}, {}, {"F"}, {}, {}, {}};
  }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    const double M = 1.0, mp = 0.1, l = 0.5;
    const double s = std::sin(x(2)), c = std::cos(x(2));
    const double d = M + mp * s * s;
    const double push = u(0) + mp * l * x(3) * x(3) * s;
    dx(0) = x(1);
    dx(1) = (push - mp * kG * s * c) / d;
    dx(2) = x(3);
    dx(3) = ((M + mp) * kG * s - c * push) / (l * d);
  }
};

// ẋ = A (x − x0) + B (u − u0).
const Eigen::Vector3d kX0(0.3, -1.2, 2.5);
constexpr double kU0 = 0.7;
class Affine final : public Plant {
 protected:
  PlantInfo do_info() const override {
    return {"affine", "1", "", {"x1", "x2", "x3"}, {}, {"u"}, {}, {}, {}};
  }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    Eigen::Matrix3d A;
    A << -1, 2, 0, 0, -3, 1, 1, 0, -2;  // det −4
    const Eigen::Vector3d B(1.0, 0.0, 2.0);
    dx = A * (x - kX0) + B * (u(0) - kU0);
  }
};

// ẋ = 1 + x²: no equilibrium whatever u.
class NoEquilibrium final : public Plant {
 protected:
  PlantInfo do_info() const override { return {"drift", "1", "", {"x"}, {}, {"u"}, {}, {}, {}}; }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>&,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    dx(0) = 1.0 + x(0) * x(0);
  }
};

// ẋ = log x − u, equilibrium x* = e^u, undefined for x <= 0: throws, or returns NaN.
class Log final : public Plant {
 public:
  explicit Log(bool throws) : throws_(throws) {}
  mutable int outside = 0;  // Calls with x <= 0.

 protected:
  PlantInfo do_info() const override { return {"log", "1", "", {"x"}, {}, {"u"}, {}, {}, {}}; }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    if (x(0) <= 0.0) {
      ++outside;
      if (throws_) throw std::runtime_error("log of a non-positive x");
    }
    dx(0) = std::log(x(0)) - u(0);  // NaN for x < 0, -inf at 0.
  }

 private:
  bool throws_;
};

template <typename P, typename... Args>
std::unique_ptr<P> configured(Args... args) {
  auto plant = std::make_unique<P>(args...);
  plant->configure({});
  return plant;
}

template <typename E>
std::string message_of(const Plant& plant, const TrimSpec& spec) {
  try {
    trim(plant, spec);
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return "";
}

TEST(Trim, MaglevFixedGapGivesTheHoldingCurrent) {
  const auto plant = configured<Maglev>();
  const TrimResult r = trim(*plant, {{{"gap", 0.008}}, {}});
  const double i_star = 0.008 * std::sqrt(kMass * kG / kCoil);
  EXPECT_NEAR(r.point.u(0), i_star, 1e-10 * i_star);
  EXPECT_EQ(r.point.x(0), 0.008);
  EXPECT_NEAR(r.point.x(1), 0.0, 1e-12);
  EXPECT_EQ(r.free, (std::vector<std::string>{"v", "i"}));
  // At the solution the terms of f_2 sum to 4g: |∂f/∂x| x = |∂f/∂i| i = 2g; f_1 = v has none.
  // (Central differences of step 6e-6 about x = 0.008 m: relative error (h/x)² ~ 6e-7.)
  EXPECT_NEAR(r.tolerance, 1e-9 * (1.0 + 4.0 * kG), 1e-5 * 1e-9 * (1.0 + 4.0 * kG));
  EXPECT_LE(r.residual_norm, r.tolerance);
  EXPECT_EQ(r.residual_norm, r.residual.cwiseAbs().maxCoeff());
  EXPECT_GT(r.iterations, 0);
}

TEST(Trim, MaglevFixedCurrentGivesTheGap) {
  const auto plant = configured<Maglev>();
  const TrimResult r = trim(*plant, {{{"i", 1.0}}, {}});
  const double x_star = std::sqrt(kCoil / (kMass * kG));
  EXPECT_NEAR(r.point.x(0), x_star, 1e-10 * x_star);
  EXPECT_NEAR(r.point.x(1), 0.0, 1e-12);
  EXPECT_EQ(r.point.u(0), 1.0);
  EXPECT_EQ(r.free, (std::vector<std::string>{"gap", "v"}));
}

TEST(Trim, IsDeterministic) {
  const auto plant = configured<Maglev>();
  const TrimSpec spec{{{"i", 1.0}}, {{"gap", 0.02}}};
  const TrimResult a = trim(*plant, spec);
  const TrimResult b = trim(*plant, spec);
  EXPECT_EQ(a.point.x, b.point.x);
  EXPECT_EQ(a.point.u, b.point.u);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(Trim, RefusesAnEquilibriumBeyondTheInputLimit) {
  const auto plant = configured<Maglev>(3.0);
  // i* = 0.05 sqrt(m g / k) = 7.14 A > 3 A.
  const std::string what = message_of<DesignError>(*plant, {{{"gap", 0.05}}, {{"i", 5.0}}});
  EXPECT_THAT(what, HasSubstr("'i' = 7.14"));
  EXPECT_THAT(what, HasSubstr("[-3, 3]"));
  // A fixed input beyond the limit is an input error.
  EXPECT_THAT(message_of<InvalidArgument>(*plant, {{{"i", 5.0}}, {}}),
              HasSubstr("fixed input 'i' = 5 is outside its limits [-3, 3]"));
}

// A trim that finds no equilibrium says so by its stage, which a configuration reader uses to
// locate it at [plant.trim].
TEST(Trim, NoEquilibriumIsAnErrorOfTheTrimStage) {
  const auto plant = configured<Maglev>(3.0);  // i* = 7.14 A is beyond the 3 A limit.
  try {
    trim(*plant, {{{"gap", 0.05}}, {{"i", 5.0}}});
    ADD_FAILURE() << "expected a DesignError";
  } catch (const DesignError& e) {
    EXPECT_EQ(e.stage(), DesignError::Stage::kTrim) << e.what();
  }
}

TEST(Trim, CartPoleFindsTheEquilibriumNearTheGuess) {
  const auto plant = configured<CartPole>();
  const TrimResult down = trim(*plant, {{{"x", 0.0}}, {{"theta", 3.0}}});
  EXPECT_NEAR(down.point.x(2), kPi, 1e-9);
  EXPECT_NEAR(down.point.u(0), 0.0, 1e-9);
  EXPECT_NEAR(down.point.x(1), 0.0, 1e-12);
  EXPECT_NEAR(down.point.x(3), 0.0, 1e-12);
  EXPECT_EQ(down.point.x(0), 0.0);
  const TrimResult up = trim(*plant, {{{"x", 0.0}}, {{"theta", 0.3}}});
  EXPECT_NEAR(up.point.x(2), 0.0, 1e-9);
  EXPECT_NEAR(up.point.u(0), 0.0, 1e-9);
  EXPECT_EQ(up.free, (std::vector<std::string>{"x_dot", "theta", "theta_dot", "F"}));
}

TEST(Trim, AffinePlantGivesItsOffsetPoint) {
  const auto plant = configured<Affine>();
  const TrimResult r = trim(*plant, {{{"u", kU0}}, {}});
  EXPECT_LT((r.point.x - kX0).cwiseAbs().maxCoeff(), 1e-12);
  // Linear f: the first step is Newton's, exact to rounding; a few Jacobians (6 evaluations
  // each) to confirm.
  EXPECT_LT(r.iterations, 100);
  // [A(:, 1:2) B] is invertible (det 9): fixing x3 determines x1, x2 and u.
  const TrimResult s = trim(*plant, {{{"x3", kX0(2)}}, {{"u", -4.0}}});
  EXPECT_LT((s.point.x - kX0).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(s.point.u(0), kU0, 1e-12);
  EXPECT_EQ(s.free, (std::vector<std::string>{"x1", "x2", "u"}));
}

TEST(Trim, RefusesUnknownDuplicateAndNonFiniteNames) {
  const auto plant = configured<Maglev>();
  const std::string unknown = message_of<InvalidArgument>(*plant, {{{"gapp", 0.01}}, {}});
  EXPECT_THAT(unknown, HasSubstr("'gapp'"));
  EXPECT_THAT(unknown, HasSubstr("did you mean 'gap'?"));
  EXPECT_THAT(unknown, HasSubstr("the states are: gap, v; the inputs are: i"));
  EXPECT_THAT(message_of<InvalidArgument>(*plant, {{{"i", 1.0}}, {{"vv", 0.0}}}),
              HasSubstr("did you mean 'v'?"));
  EXPECT_THAT(message_of<InvalidArgument>(*plant, {{{"i", 1.0}, {"i", 2.0}}, {}}),
              HasSubstr("given twice"));
  EXPECT_THAT(message_of<InvalidArgument>(*plant, {{{"i", 1.0}}, {{"i", 2.0}}}),
              HasSubstr("both fixed and in start"));
  EXPECT_THAT(message_of<InvalidArgument>(*plant, {{{"i", std::nan("")}}, {}}),
              HasSubstr("not finite"));
  Maglev unconfigured;
  EXPECT_THROW(trim(unconfigured, {{{"i", 1.0}}, {}}), InvalidArgument);
}

TEST(Trim, RefusesTheWrongNumberOfFixedValues) {
  const auto plant = configured<Maglev>();
  const std::string none = message_of<InvalidArgument>(*plant, {});
  EXPECT_THAT(none, HasSubstr("trim fixes 0 of 3 unknowns"));
  EXPECT_THAT(none, HasSubstr("2 equations"));
  EXPECT_THAT(none, HasSubstr("must fix exactly 1 of the 3 states and inputs (fix 1 more)"));
  const std::string all =
      message_of<InvalidArgument>(*plant, {{{"gap", 0.01}, {"v", 0.0}, {"i", 1.0}}, {}});
  EXPECT_THAT(all, HasSubstr("trim fixes 3 of 3 unknowns"));
  EXPECT_THAT(all, HasSubstr("(free 2)"));
}

TEST(Trim, ReportsAPlantWithoutEquilibrium) {
  const auto plant = configured<NoEquilibrium>();
  const std::string what = message_of<DesignError>(*plant, {{{"u", 1.0}}, {{"x", 2.0}}});
  EXPECT_THAT(what, HasSubstr("no equilibrium was found"));
  // min over x of 1 + x² is 1, at x = 0.
  EXPECT_THAT(what, HasSubstr("smallest residual reached is max |f_i| = 1 "));
  EXPECT_THAT(what, HasSubstr("state 'x'"));
  EXPECT_THAT(what, HasSubstr("[plant.trim.start]"));
  EXPECT_THAT(what, HasSubstr("(u = 1)"));
}

// The first Newton step from a large gap (or x) lands where the plant is undefined: the step
// is rejected, never an escaped exception or a NaN.
TEST(Trim, SurvivesTrialPointsOutsideThePlantsDomain) {
  const auto maglev = configured<Maglev>();
  const double x_star = std::sqrt(kCoil / (kMass * kG));
  for (double start : {0.05, 0.2, 1.0}) {
    try {
      const TrimResult r = trim(*maglev, {{{"i", 1.0}}, {{"gap", start}}});
      EXPECT_NEAR(r.point.x(0), x_star, 1e-10 * x_star) << "start " << start;
    } catch (const DesignError& e) {
      EXPECT_THAT(e.what(), HasSubstr("no equilibrium was found")) << "start " << start;
    }
  }
  EXPECT_GT(maglev->outside, 0);  // The searches did go there.
  for (bool throws : {true, false}) {
    const auto log = configured<Log>(throws);
    try {
      const TrimResult r = trim(*log, {{{"u", 0.5}}, {{"x", 10.0}}});
      EXPECT_NEAR(r.point.x(0), std::exp(0.5), 1e-10);
    } catch (const DesignError& e) {
      EXPECT_THAT(e.what(), HasSubstr("no equilibrium was found"));
    }
    EXPECT_GT(log->outside, 0);
  }
}

TEST(Trim, ReportsAStartWhereThePlantIsUndefined) {
  const auto plant = configured<Maglev>();
  const std::string what = message_of<DesignError>(*plant, {{{"i", 1.0}}, {{"gap", -0.01}}});
  EXPECT_THAT(what, HasSubstr("fail at the start point"));
  EXPECT_THAT(what, HasSubstr("gap <= 0"));
}

using test::FlexibleArm;

// f at the trimmed point, evaluated here: every |f_i| within the reported tolerance.
void expect_equilibrium(const Plant& plant, const TrimResult& r) {
  Eigen::VectorXd f(plant.num_states());
  plant.derivatives(0.0, r.point.x, r.point.u, f);
  EXPECT_LE(f.cwiseAbs().maxCoeff(), r.tolerance);
  EXPECT_EQ(f, r.residual);
}

// The arm: the equilibrium at q1 = 1 rad needs m g l sin 1 = 2.48 of the 10 N·m. From
// the default start (everything 0) the first search lands with u clamped, where f is flat in
// u; the continuation from q1 = 0 finds it. The velocities are exactly 0 (not 1e-17).
TEST(Trim, FlexibleArmAtOneRadianFromTheDefaultStart) {
  const auto plant = configured<FlexibleArm>();
  const TrimResult r = trim(*plant, {{{"q1", 1.0}}, {}});
  const double u = FlexibleArm::kMgl * std::sin(1.0);
  EXPECT_EQ(r.point.x(0), 1.0);
  EXPECT_NEAR(r.point.u(0), u, 1e-12);
  EXPECT_NEAR(r.point.x(2), 1.0 + u / FlexibleArm::kSpring, 1e-12);
  EXPECT_EQ(r.point.x(1), 0.0);
  EXPECT_EQ(r.point.x(3), 0.0);
  expect_equilibrium(*plant, r);
  // The same from a start guess, and at 0.5 rad: the direct search.
  const TrimResult g = trim(*plant, {{{"q1", 1.0}}, {{"u", 2.0}, {"q2", 1.0}}});
  EXPECT_NEAR(g.point.u(0), u, 1e-12);
  const TrimResult half = trim(*plant, {{{"q1", 0.5}}, {}});
  EXPECT_NEAR(half.point.u(0), FlexibleArm::kMgl * std::sin(0.5), 1e-12);
  // Deterministic, continuation included.
  const TrimResult again = trim(*plant, {{{"q1", 1.0}}, {}});
  EXPECT_EQ(again.point.x, r.point.x);
  EXPECT_EQ(again.point.u, r.point.u);
  EXPECT_EQ(again.iterations, r.iterations);
}

// m g l = 12 N·m: q1 = 1.2 needs u = 12 sin 1.2 = 11.18 of the 10 N·m, which the plant clamps.
// The refusal names the input, the limit and where the equilibrium reaches it (sin q1 = 10/12),
// and the need extrapolated along the equilibria (12 sin 1.2 s is not quadratic in s: within
// 0.5%).
TEST(Trim, RefusesAnArmThatNeedsMoreThanItsLimitNamingTheNeed) {
  const auto plant = configured<FlexibleArm>(12.0);
  const std::string what = message_of<DesignError>(*plant, {{{"q1", 1.2}}, {}});
  EXPECT_THAT(what, HasSubstr("the equilibrium needs about 'u' = "));
  EXPECT_THAT(what,
              HasSubstr(" N·m, outside its limits [-10, 10]: more than the actuator can give"));
  const std::size_t at = what.find("about 'u' = ");
  ASSERT_NE(at, std::string::npos);
  const double need = std::stod(what.substr(at + 12));
  EXPECT_NEAR(need, 12.0 * std::sin(1.2), 0.005 * 12.0 * std::sin(1.2));
  EXPECT_THAT(
      what,
      HasSubstr("reaches 'u' = 10 N·m at q1 = " + format_number(std::asin(10.0 / 12.0)) + " ("));
  EXPECT_THAT(what, HasSubstr("max |f| = "));
  EXPECT_THAT(what, HasSubstr("where the plant clamps 'u'"));
  // Below the limit's angle the same arm trims.
  const TrimResult r = trim(*plant, {{{"q1", 0.9}}, {}});
  EXPECT_NEAR(r.point.u(0), 12.0 * std::sin(0.9), 1e-12);
  expect_equilibrium(*plant, r);
}

// ẋ = 1 + x², u does nothing: at the fixed x = 1 the residual is 2 whatever u. The refusal
// prints the fixed value as given, not a point of the differences about it (0.999994), and does
// not blame the actuator.
class Unreachable final : public Plant {
 protected:
  PlantInfo do_info() const override {
    return {"unreachable", "1", "", {"x"}, {}, {"u"}, {}, {-1.0}, {1.0}};
  }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>&,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    dx(0) = 1.0 + x(0) * x(0);
  }
};

TEST(Trim, ARefusalPrintsTheFixedValueAsGiven) {
  const auto plant = configured<Unreachable>();
  const std::string what = message_of<DesignError>(*plant, {{{"x", 1.0}}, {{"u", 0.5}}});
  EXPECT_THAT(what, HasSubstr("max |f_i| = 2 (the equation of state 'x') at x = 1, u = 0.5,"));
  EXPECT_THAT(what, Not(HasSubstr("actuator")));
}

}  // namespace trim_test
}  // namespace
}  // namespace smc
