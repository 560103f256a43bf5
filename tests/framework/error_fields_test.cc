// The typed fields of core errors that a configuration reader locates them by, instead of the
// text: each option validator throws ParameterError naming its group ("simulation", "metrics",
// "settling", "uncertainty") and the option, and a failed design step says its stage.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/component.h>
#include <smc/core/design.h>
#include <smc/core/integrator.h>
#include <smc/core/law_design.h>
#include <smc/core/metrics.h>
#include <smc/core/reaching_law.h>
#include <smc/core/simulation.h>
#include <smc/core/smoothing.h>
#include <smc/core/uncertainty.h>
#include <smc/core/verdict.h>
#include <smc/designers/lqr.h>
#include <smc/designers/pole_placement.h>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace smc {
namespace {
namespace error_fields_test {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One bad value of one option: what the validator must name, and the words of the fix.
struct BadOption {
  std::string component;
  std::string field;
  std::function<void()> check;  // Runs the validator on valid options but this one value.
  std::string fix;
};

// validate(SimulationOptions) for one state and one input, after `change`.
std::function<void()> simulation(std::function<void(SimulationOptions&)> change) {
  return [change] {
    SimulationOptions o;
    change(o);
    validate(o, 1, 1, 0);
  };
}

std::function<void()> metrics(std::function<void(MetricOptions&)> change) {
  return [change] {
    MetricOptions o;
    change(o);
    validate(o);
  };
}

std::function<void()> settle(std::function<void(SettleOptions&)> change) {
  return [change] {
    SettleOptions o;
    change(o);
    validate(o);
  };
}

// rho_from_bounds for a two-state, one-input plant with valid bounds but for `change`.
std::function<void()> bounds(std::function<void(UncertaintyBounds&)> change) {
  return [change] {
    const Eigen::MatrixXd B = Eigen::Vector2d(0.0, 1.0);
    const Eigen::MatrixXd L = Eigen::RowVector2d(-1.0, -2.0);
    UncertaintyBounds b;
    change(b);
    (void)rho_from_bounds(B, L, b);
  };
}

std::vector<BadOption> bad_options() {
  using S = SimulationOptions;
  return {
      {"simulation", "dt", simulation([](S& o) { o.dt = 0.0; }), "e.g. dt = 0.001"},
      {"simulation", "dt", simulation([](S& o) { o.dt = kNaN; }), "e.g. dt = 0.001"},
      {"simulation", "t_final", simulation([](S& o) { o.t_final = -1.0; }), "e.g. t_final = 15"},
      {"simulation", "t_final", simulation([](S& o) { o.t_final = o.dt = 1e101; }),
       "give a shorter run"},
      {"simulation", "t_final", simulation([](S& o) {
         o.t_final = 1e5;
         o.dt = 1e-3;
       }),
       "or raise max_steps"},
      {"simulation", "t_final", simulation([](S& o) { o.t_final = 1.0005; }),
       "make t_final a multiple of dt"},
      {"simulation", "max_steps", simulation([](S& o) { o.max_steps = 0.5; }), "must be >= 1"},
      {"simulation", "control_period", simulation([](S& o) { o.control_period = 5e-4; }),
       "give control_period >= dt"},
      {"simulation", "control_period", simulation([](S& o) { o.control_period = 2.5e-3; }),
       "give e.g. control_period = 0.002"},
      {"simulation", "divergence_limit", simulation([](S& o) { o.divergence_limit = 0.0; }),
       "e.g. divergence_limit = 1e6"},
      {"simulation", "divergence_limit", simulation([](S& o) { o.divergence_limit = 1e200; }),
       "give e.g. 1e6"},
      {"simulation", "output_every", simulation([](S& o) { o.output_every = 0; }),
       "must be >= 1 (1 logs every step)"},
      {"simulation", "initial_state", simulation([](S& o) { o.x0 = Eigen::Vector2d::Zero(); }),
       "give one per state"},
      {"simulation", "initial_state",
       simulation([](S& o) { o.x0 = Eigen::VectorXd::Constant(1, kNaN); }), "give finite numbers"},
      {"simulation", "initial_state",
       simulation([](S& o) { o.x0 = Eigen::VectorXd::Constant(1, 1e7); }),
       "give a smaller initial state"},
      {"simulation", "max_memory_mb", simulation([](S& o) { o.max_memory_mb = 0.0; }),
       "e.g. max_memory_mb = 1024"},
      {"simulation", "max_memory_mb", simulation([](S& o) { o.max_memory_mb = 1e-3; }),
       "set simulation.output_every ="},
      {"metrics", "chatter_cutoff_hz", metrics([](MetricOptions& o) { o.chatter_cutoff_hz = 0; }),
       "e.g. 10"},
      {"metrics", "reaching_epsilon", metrics([](MetricOptions& o) { o.reaching_epsilon = -1; }),
       "must be >= 0"},
      {"metrics", "reaching_tolerance",
       metrics([](MetricOptions& o) { o.reaching_tolerance = 1.0; }), "e.g. 0.01"},
      {"metrics", "switch_band", metrics([](MetricOptions& o) { o.switch_band = 1.0; }),
       "e.g. 1e-9"},
      {"settling", "window", metrics([](MetricOptions& o) { o.final_window = 0.0; }), "e.g. 0.2"},
      {"settling", "error_band", metrics([](MetricOptions& o) { o.settling_band = 1.0; }),
       "e.g. 0.02"},
      {"settling", "error_band", settle([](SettleOptions& o) { o.error_band = -0.1; }),
       "e.g. 0.02"},
      {"settling", "rate_band", settle([](SettleOptions& o) { o.rate_band = 1.5; }), "e.g. 0.02"},
      {"uncertainty", "v_max", bounds([](UncertaintyBounds& b) { b.v_max = -1.0; }),
       "must be a finite bound >= 0"},
      {"uncertainty", "w_max", bounds([](UncertaintyBounds& b) { b.w_max = kNaN; }),
       "must be a finite bound >= 0"},
      {"uncertainty", "delta_A",
       bounds([](UncertaintyBounds& b) { b.delta_A = Eigen::MatrixXd::Zero(2, 3); }),
       "must be 2x2, got 2x3"},
      {"uncertainty", "delta_B",
       bounds([](UncertaintyBounds& b) { b.delta_B = Eigen::MatrixXd::Zero(2, 2); }),
       "must be 2x1, got 2x2"},
  };
}

// The options each row starts from pass: a row fails only for its one value.
TEST(ErrorFields, TheValidOptionsTheRowsChangePass) {
  EXPECT_NO_THROW(simulation([](SimulationOptions&) {})());
  EXPECT_NO_THROW(metrics([](MetricOptions&) {})());
  EXPECT_NO_THROW(settle([](SettleOptions&) {})());
  EXPECT_NO_THROW(bounds([](UncertaintyBounds& b) {
    b.v_max = 0.5;
    b.w_max = 0.5;
    b.delta_A = Eigen::MatrixXd::Zero(2, 2);
    b.delta_B = Eigen::MatrixXd::Constant(2, 1, 0.1);
  })());
}

TEST(ErrorFields, EachOptionValidatorNamesItsGroupAndOption) {
  for (const BadOption& row : bad_options()) {
    const std::string name = row.component + "." + row.field;
    try {
      row.check();
      ADD_FAILURE() << name << ": accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.component(), row.component) << e.what();
      EXPECT_EQ(e.parameter(), row.field) << e.what();
      EXPECT_THAT(e.detail(), HasSubstr(row.fix)) << name;
      // The detail is the message without the key, so that a reader can put the key's
      // location in front of it; the message itself names the key first.
      EXPECT_THAT(e.detail(), Not(HasSubstr(name + " "))) << e.detail();
      EXPECT_EQ(std::string(e.what()), name + ": " + e.detail());
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": not a ParameterError: " << e.what();
    }
  }
}

// A one-input plant ẋ = A x + B u.
LinearModel model(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  LinearModel m{A, B, {}, {"u"}};
  for (Eigen::Index i = 0; i < A.rows(); ++i) m.state_names.push_back("x" + std::to_string(i + 1));
  return m;
}

// The stage of the DesignError that design_controller throws, or none.
std::optional<DesignError::Stage> stage_of(const LinearModel& m, const SurfaceDesigner& designer,
                                           const ReachingLaw& law, const DesignOptions& options,
                                           std::string* what = nullptr) {
  try {
    (void)design_controller(m, designer, law, options);
  } catch (const DesignError& e) {
    if (what != nullptr) *what = e.what();
    return e.stage();
  }
  return std::nullopt;
}

// A double integrator x1' = x2, x2' = u, and a law that designs for it.
const LinearModel kDoubleIntegrator =
    model((Eigen::Matrix2d() << 0.0, 1.0, 0.0, 0.0).finished(), Eigen::Vector2d(0.0, 1.0));

std::unique_ptr<ReachingLaw> unit_vector() {
  return make_unit_vector_reaching(Eigen::MatrixXd::Constant(1, 1, -3.0), 1.0);
}

TEST(ErrorFields, TheDoubleIntegratorDesignsWithoutTheFaultsBelow) {
  DesignOptions options;
  options.tracked_outputs = {"x1"};  // The position can be held: no transmission zero at 0.
  EXPECT_EQ(stage_of(kDoubleIntegrator, LqrDesigner(Eigen::Matrix2d::Identity()), *unit_vector(),
                     options),
            std::nullopt);
}

// Two modes (1, 2) that the input does not reach: no sliding surface places them.
TEST(ErrorFields, AnUnplaceableSurfaceIsAnErrorOfTheSurfaceStage) {
  const LinearModel m =
      model(Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal(), Eigen::Vector3d(0.0, 0.0, 1.0));
  std::string what;
  EXPECT_EQ(
      stage_of(m, PolePlacementDesigner(Eigen::Vector2cd(-1.0, -2.0)), *unit_vector(), {}, &what),
      DesignError::Stage::kSurface);
  EXPECT_THAT(what, HasSubstr("controllable"));
}

// A law whose own design fails as a linear-algebra routine would (a DesignError without a
// stage), or whose Φ does not fit the plant.
class FailingLaw final : public ReachingLaw {
 public:
  explicit FailingLaw(Eigen::Index phi_size) : phi_(-Eigen::MatrixXd::Identity(phi_size, 1)) {}
  std::string name() const override { return "failing"; }
  Eigen::Index size() const override { return 1; }
  const Eigen::MatrixXd& Phi() const override { return phi_; }
  void psi(const Eigen::Ref<const Eigen::VectorXd>&, const Smoothing&,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    psi.setZero();
  }
  LawDesign design(const LawDesignContext&) const override {
    throw DesignError("lyap: A and -A share an eigenvalue");
  }

 private:
  Eigen::MatrixXd phi_;
};

TEST(ErrorFields, AFailingLawIsAnErrorOfTheLawStage) {
  const LqrDesigner lqr(Eigen::Matrix2d::Identity());
  std::string what;
  EXPECT_EQ(stage_of(kDoubleIntegrator, lqr, FailingLaw(1), {}, &what), DesignError::Stage::kLaw);
  EXPECT_THAT(what, HasSubstr("lyap: A and -A share an eigenvalue"));
  // Φ of 2 rows for one sliding variable.
  EXPECT_EQ(stage_of(kDoubleIntegrator, lqr, FailingLaw(2), {}, &what), DesignError::Stage::kLaw);
  EXPECT_THAT(what, HasSubstr("the plant needs a finite 1x1 one"));
}

// An input uncertainty ΔB = −B can cancel the control: no ρ suffices.
TEST(ErrorFields, TooLargeAnInputUncertaintyIsAnErrorOfTheUncertaintyStage) {
  DesignOptions options;
  options.uncertainty = UncertaintyBounds{};
  options.uncertainty->delta_B = -kDoubleIntegrator.B;
  EXPECT_EQ(stage_of(kDoubleIntegrator, LqrDesigner(Eigen::Matrix2d::Identity()), *unit_vector(),
                     options),
            DesignError::Stage::kUncertainty);
}

// The velocity of a double integrator cannot be held at a constant nonzero value: the plant has
// a transmission zero at s = 0 from u to x2.
TEST(ErrorFields, AnUnholdableOutputIsAnErrorOfTheFeedforwardStage) {
  DesignOptions options;
  options.tracked_outputs = {"x2"};
  std::string what;
  EXPECT_EQ(stage_of(kDoubleIntegrator, LqrDesigner(Eigen::Matrix2d::Identity()), *unit_vector(),
                     options, &what),
            DesignError::Stage::kFeedforward);
  EXPECT_THAT(what, HasSubstr("transmission zero at s = 0"));
}

// A linear-algebra routine called on its own has no stage.
TEST(ErrorFields, ADesignErrorOutsideADesignHasNoStage) {
  EXPECT_EQ(DesignError("place: (A, B) is not controllable").stage(), DesignError::Stage::kNone);
}

// The integrator's tolerances are its own parameters: refused by the integrator, by name.
TEST(ErrorFields, Dopri5RefusesEachToleranceByName) {
  const IntegratorComponent& dopri5 = find_component(integrators(), "dopri5", "integrator");
  for (const char* name : {"rtol", "atol"}) {
    for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
      ParameterSet p = resolve_component_parameters(dopri5.info, {});
      p.set(name, bad);
      try {
        (void)dopri5.build(p, 2, 1e-3);
        ADD_FAILURE() << name << " = " << bad << " was accepted";
      } catch (const ParameterError& e) {
        EXPECT_EQ(e.component(), "dopri5");
        EXPECT_EQ(e.parameter(), name);
        // A bound it refuses says what to give; a NaN is refused as the value is set.
        EXPECT_THAT(e.what(), testing::HasSubstr(std::isfinite(bad) ? "e.g." : "give finite"));
      }
    }
  }
  ParameterSet good = resolve_component_parameters(dopri5.info, {});
  EXPECT_NE(dopri5.build(good, 2, 1e-3), nullptr);
}

}  // namespace error_fields_test
}  // namespace
}  // namespace smc
