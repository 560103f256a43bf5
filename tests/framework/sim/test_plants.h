#pragma once
// Small plants with known solutions for the simulator's analytic tests.

#include <smc/core/plant.h>
#include <smc/core/rk4_step.h>
#include <Eigen/Core>
#include <atomic>
#include <string>
#include <vector>

namespace smc::test {

// ẋ = A x + B u, no limits, names x1.., u1...
class LinearTestPlant final : public Plant {
 public:
  LinearTestPlant(Eigen::MatrixXd A, Eigen::MatrixXd B) : A_(std::move(A)), B_(std::move(B)) {}

 protected:
  PlantInfo do_info() const override {
    PlantInfo info;
    info.name = "linear_test";
    info.version = "1";
    for (Eigen::Index i = 0; i < A_.rows(); ++i)
      info.state_names.push_back("x" + std::to_string(i + 1));
    for (Eigen::Index j = 0; j < B_.cols(); ++j)
      info.input_names.push_back("u" + std::to_string(j + 1));
    return info;
  }
  LinearModel do_linear_model() const override {
    LinearModel m;
    m.A = A_;
    m.B = B_;
    return m;
  }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    dx.noalias() = A_ * x;
    dx.noalias() += B_ * u;
  }

 private:
  Eigen::MatrixXd A_;
  Eigen::MatrixXd B_;
};

// x1' = x2, x2' = -x1 - 0.5 x2 + u, stepping itself (smc::rk4_step, as SMC_PLANT_RK4_STEP
// does) and counting its own steps; with `decline`, it offers none (returns false).
class SelfSteppingPlant final : public Plant {
 public:
  explicit SelfSteppingPlant(bool decline = false) : decline_(decline) {}
  long long own_steps() const { return own_steps_.load(); }

 protected:
  PlantInfo do_info() const override {
    PlantInfo info;
    info.name = "self_stepping";
    info.version = "1";
    info.state_names = {"x1", "x2"};
    info.input_names = {"u"};
    return info;
  }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    dx(0) = x(1);
    dx(1) = -x(0) - 0.5 * x(1) + u(0);
  }
  bool do_rk4_step(double t0, double t1, const double* u, double* x) const override {
    if (decline_) return false;
    ++own_steps_;
    return ::smc::rk4_step<2, 1>(
        t0, t1, u, x,
        [this](double t, const Eigen::Ref<const Eigen::VectorXd>& xs,
               const Eigen::Ref<const Eigen::VectorXd>& us,
               Eigen::Ref<Eigen::VectorXd> dx) { do_derivatives(t, xs, us, dx); });
  }

 private:
  bool decline_;
  mutable std::atomic<long long> own_steps_{0};
};

// ẋ_i = −x_i + u for `states` states (a parameter, default 2), with SMC_PLANT_RK4_STEP written
// for 2: configured to another size its own step declines.
class ResizablePlant final : public Plant {
 protected:
  PlantInfo do_info() const override {
    PlantInfo info;
    info.name = "resizable";
    info.version = "1";
    for (int i = 0; i < states_; ++i) info.state_names.push_back("x" + std::to_string(i + 1));
    info.input_names = {"u"};
    return info;
  }
  std::vector<ParameterSpec> do_parameters() const override {
    return {{"states", ParameterKind::kScalar, "number of states", "", 2.0, {}}};
  }
  void do_configure(const ParameterSet& p) override {
    states_ = static_cast<int>(p.scalar("states"));
  }
  void do_derivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    for (Eigen::Index i = 0; i < x.size(); ++i) dx(i) = -x(i) + u(0);
  }
  SMC_PLANT_RK4_STEP(ResizablePlant, 2, 1)

 private:
  int states_ = 2;
};

// A plant whose derivatives throw once t passes `fail_after`.
class FailingPlant final : public Plant {
 public:
  explicit FailingPlant(double fail_after) : fail_after_(fail_after) {}

 protected:
  PlantInfo do_info() const override {
    PlantInfo info;
    info.name = "failing";
    info.version = "1";
    info.state_names = {"x"};
    info.input_names = {"u"};
    return info;
  }
  void do_derivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    if (t > fail_after_) throw std::runtime_error("the model left its table at x = 3.5");
    dx(0) = -x(0) + u(0);
  }

 private:
  double fail_after_;
};

}  // namespace smc::test
