// Numerical linearization against analytic Jacobians.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/linearize.h>
#include <cmath>

namespace smc {
namespace {
namespace linearize_test {

// ẋ1 = x2, ẋ2 = −sin x1 − 0.1 x2 + u² + u: a pendulum with a nonlinear input.
class Pendulum final : public Plant {
 protected:
  PlantInfo do_info() const override {
    return {"pendulum", "1", "", {"th", "om"}, {}, {"tau"}, {}, {}, {}};
  }
  LinearModel do_linear_model() const override {
    LinearModel m;
    m.A = Eigen::Matrix2d::Zero();
    m.B = Eigen::Vector2d::Zero();
    return m;
  }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    dx(0) = x(1);
    dx(1) = -std::sin(x(0)) - 0.1 * x(1) + u(0) * u(0) + u(0);
  }
};

TEST(Linearize, MatchesTheAnalyticJacobianAwayFromZero) {
  Pendulum p;
  p.configure({});
  const Eigen::Vector2d x0(0.7, -2.0);
  const Eigen::VectorXd u0 = Eigen::VectorXd::Constant(1, 1.5);
  const LinearModel m = linearize(p, x0, u0);
  Eigen::Matrix2d A;
  A << 0, 1, -std::cos(0.7), -0.1;
  const Eigen::Vector2d B(0.0, 2.0 * 1.5 + 1.0);
  // Central differences: truncation O(h²·f''') with h ≈ 6e-6·max(1, |z|), i.e. ~1e-10.
  EXPECT_LT((m.A - A).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((m.B - B).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(m.state_names, (std::vector<std::string>{"th", "om"}));
  EXPECT_EQ(m.input_names, (std::vector<std::string>{"tau"}));
}

TEST(Linearize, RefusesAnUnconfiguredPlantAndWrongSizes) {
  Pendulum p;
  EXPECT_THROW(linearize(p, Eigen::Vector2d::Zero(), Eigen::VectorXd::Zero(1)), InvalidArgument);
  p.configure({});
  try {
    linearize(p, Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(1));
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("2 states and 1 input"));
  }
}

// The same pendulum without an analytic model, hanging at θ = π with u = 0.5 holding nothing:
// the default linear_model() linearizes the truth about the plant's operating point.
class PendulumWithoutModel final : public Plant {
 protected:
  PlantInfo do_info() const override {
    return {"pendulum", "1", "", {"th", "om"}, {}, {"tau"}, {}, {}, {}};
  }
  OperatingPoint do_operating_point() const override {
    return {Eigen::Vector2d(std::acos(-1.0), 0.0), Eigen::VectorXd::Constant(1, 0.5)};
  }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    dx(0) = x(1);
    dx(1) = -std::sin(x(0)) - 0.1 * x(1) + u(0) * u(0) + u(0);
  }
};

TEST(Linearize, IsTheDefaultLinearModelAboutTheOperatingPoint) {
  PendulumWithoutModel p;
  p.configure({});
  const LinearModel m = p.linear_model();
  // ∂/∂θ (−sin θ) at π is +1 (the pendulum is inverted about the linearization's view).
  Eigen::Matrix2d A;
  A << 0, 1, 1, -0.1;
  EXPECT_LT((m.A - A).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(m.B(1, 0), 2.0 * 0.5 + 1.0, 1e-9);
  EXPECT_EQ(m.state_names, (std::vector<std::string>{"th", "om"}));
}

TEST(Plant, DefaultActualInputsClampToTheDeclaredLimits) {
  class Limited final : public Plant {
   protected:
    PlantInfo do_info() const override {
      return {"limited", "1", "", {"x"}, {}, {"a", "b"}, {}, {-1.0, -2.0}, {1.0, 2.0}};
    }
    void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u,
                        Eigen::Ref<Eigen::VectorXd> dx) const override {
      dx(0) = -x(0) + u.sum();
    }
  } p;
  p.configure({});
  Eigen::Vector2d actual;
  p.actual_inputs(Eigen::VectorXd::Zero(1), Eigen::Vector2d(5.0, -0.5), actual);
  EXPECT_EQ(actual, Eigen::Vector2d(1.0, -0.5));
  EXPECT_THROW(p.actual_inputs(Eigen::VectorXd::Zero(2), Eigen::Vector2d::Zero(), actual),
               InvalidArgument);
}

}  // namespace linearize_test
}  // namespace
}  // namespace smc
