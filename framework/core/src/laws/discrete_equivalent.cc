// Utkin's discrete equivalent control: s[k+1] = 0 on the sampled nominal model.
#include <smc/base/error.h>
#include <smc/core/component.h>
#include <smc/core/law_design.h>
#include <smc/core/reaching_law.h>

#include "laws/diagonal_law.h"

namespace smc {

namespace {

constexpr const char* kName = "discrete_equivalent";

class DiscreteEquivalent final : public detail::DiagonalLaw {
 public:
  explicit DiscreteEquivalent(Eigen::Index m) : DiagonalLaw(Eigen::VectorXd::Zero(m)) {}
  std::string name() const override { return kName; }
  void psi(const Eigen::Ref<const Eigen::VectorXd>& /*s*/, const Smoothing& /*smoothing*/,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    psi.setZero();
  }
  void explicit_step(const Eigen::Ref<const Eigen::VectorXd>& /*s*/, const Smoothing& /*smoothing*/,
                     double /*T*/, Eigen::Ref<Eigen::VectorXd> s_next) override {
    s_next.setZero();
  }
  bool sampled_only() const override { return true; }
  CodeModel code_model() const override {
    return CodeModel::refused(kName,
                              "Utkin's discrete equivalent control acts on the sampled model, "
                              "whose controller is not generated yet");
  }
  bool step_reaches_zero(const Eigen::Ref<const Eigen::VectorXd>& /*s*/,
                         const Smoothing& /*smoothing*/, double /*T*/, bool /*implicit*/,
                         Eigen::Ref<Eigen::VectorXd> /*work*/) const override {
    return true;
  }
  LawDesign design(const LawDesignContext& c) const override {
    LawDesign d = ReachingLaw::design(c);
    d.formula = "u[k] = (G Gamma)^-1 (0 - G Phi x[k]): s[k+1] = 0, scaled into the input limits";
    return d;
  }
};

}  // namespace

std::unique_ptr<ReachingLaw> make_discrete_equivalent_reaching(Eigen::Index m) {
  if (m < 1) throw InvalidArgument("discrete_equivalent: needs at least one sliding variable");
  return std::make_unique<DiscreteEquivalent>(m);
}

namespace reaching_law {

const ReachingLawComponent& discrete_equivalent_component() {
  static const ReachingLawComponent c{
      {kName,
       "Utkin's discrete equivalent control: s[k+1] = 0 on the sampled model, scaled into the "
       "input limits (needs [reaching] discretization = \"explicit\")",
       {},
       parameter_set({})},
      [](const ParameterSet& /*p*/, Eigen::Index m) {
        return make_discrete_equivalent_reaching(m);
      }};
  return c;
}

}  // namespace reaching_law

}  // namespace smc
