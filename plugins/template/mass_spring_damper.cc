// A mass on a spring with a damper, pushed by a force: the smc plant-plugin template.
//   m x'' = -k x - c x' - friction tanh(x' / 0.01) + F,  F limited to +-force_max.
// Copy this project (or run `smc new-plant NAME`) and change the model.
//
// The nominal model and the truth: smc designs on this plant configured with [plant.params]
// (the nominal model) and flies it configured with [plant.params] and then [plant.truth] (the
// truth). So any parameter can be wrong in the truth without the design knowing: give the
// truth's values under [plant.truth], or let a study (`smc montecarlo`, the scenarios of
// `smc tune` and `smc compare`) vary them. `friction` is a parameter for the truth: its default
// 0 keeps the nominal model frictionless (and smooth), a truth sets it.

#include <smc/plugin_api.h>

#include <algorithm>
#include <cmath>

namespace {

class MassSpringDamper final : public smc::Plant {
 protected:
  // Names, units and input limits. Names must be unique; the name must equal the file stem.
  smc::PlantInfo do_info() const override {
    smc::PlantInfo info;
    info.name = "mass_spring_damper";
    info.version = "1.0.0";
    info.description = "mass-spring-damper driven by a limited force";
    info.state_names = {"x", "v"};
    info.state_units = {"m", "m/s"};
    info.input_names = {"F"};
    info.input_units = {"N"};
    info.input_min = {-force_max_};
    info.input_max = {force_max_};
    // No do_linear_model() is given, so smc linearizes derivatives() of the nominal plant
    // numerically, which is its Jacobian: `smc plugins --check` then fails on any mismatch. A
    // plant with a do_linear_model() of its own that leaves effects out on purpose says false,
    // and the mismatch is a warning.
    info.linear_model_is_jacobian = true;
    return info;
  }

  // Parameters with defaults; `smc plugins` lists them, configs set them under [plant.params].
  std::vector<smc::ParameterSpec> do_parameters() const override {
    using smc::ParameterKind;
    return {{"m", ParameterKind::kScalar, "mass, > 0", "kg", 1.0},
            {"k", ParameterKind::kScalar, "spring stiffness, >= 0", "N/m", 4.0},
            {"c", ParameterKind::kScalar, "damping, >= 0", "N s/m", 0.4},
            {"friction", ParameterKind::kScalar,
             "dry friction force, >= 0 (smoothed over 0.01 m/s); 0 in the nominal model, set it "
             "under [plant.truth]",
             "N", 0.0},
            {"force_max", ParameterKind::kScalar, "force limit, > 0", "N", 20.0}};
  }

  // Check everything first, then commit: a refused value leaves the plant as it was.
  void do_configure(const smc::ParameterSet& p) override {
    const double m = p.scalar("m"), k = p.scalar("k"), c = p.scalar("c");
    const double friction = p.scalar("friction"), force_max = p.scalar("force_max");
    if (!(m > 0.0)) throw smc::InvalidArgument("m must be > 0 kg; give e.g. m = 1");
    if (k < 0.0 || c < 0.0) throw smc::InvalidArgument("k and c must be >= 0");
    if (!(friction >= 0.0)) throw smc::InvalidArgument("friction must be >= 0 N");
    if (!(force_max > 0.0)) throw smc::InvalidArgument("force_max must be > 0 N");
    m_ = m, k_ = k, c_ = c, friction_ = friction, force_max_ = force_max;
  }

  // The dynamics, as configured. No linear model is given: smc linearizes the nominal plant's
  // about x = 0, F = 0 (or the trim). It must not allocate or change the plant, and may be
  // called from several threads.
  void do_derivatives(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    const double force = std::clamp(u(0), -force_max_, force_max_);
    dx(0) = x(1);
    dx(1) = (-k_ * x(0) - c_ * x(1) - friction_ * std::tanh(x(1) / 0.01) + force) / m_;
  }

  // Optional: RK4 steps with do_derivatives inlined (2 states, 1 input), the simulator's RK4
  // over derivatives() to rounding, with one call into the plugin per step instead of four.
  SMC_PLANT_RK4_STEP(MassSpringDamper, 2, 1)

 private:
  double m_ = 1.0, k_ = 4.0, c_ = 0.4, friction_ = 0.0, force_max_ = 20.0;
};

}  // namespace

SMC_REGISTER_PLANT(MassSpringDamper)
