#include <smc/base/error.h>
#include <smc/core/law_design.h>
#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>

namespace smc {

LawDesign ReachingLaw::design(const LawDesignContext& /*context*/) const {
  LawDesign d;
  d.formula = "s' = Phi s + psi(s), u = L x + (G B)^-1 psi(s)";
  d.matrices = {{"Phi", "Phi", Phi(), TermAxis::kSliding, TermAxis::kSliding, false}};
  return d;
}

CodeModel ReachingLaw::code_model() const {
  return CodeModel::refused(name(), "the '" + name() + "' reaching law has no code generator");
}

CodeModel code_model(const Smoothing& smoothing) {
  CodeModel model;
  model.kind = smoothing.name();
  model.add("width", smoothing.width());
  return model;
}

void ReachingLaw::explicit_step(const Eigen::Ref<const Eigen::VectorXd>& s,
                                const Smoothing& smoothing, double T,
                                Eigen::Ref<Eigen::VectorXd> s_next) {
  psi(s, smoothing, s_next);
  s_next.noalias() += Phi() * s;
  s_next = s + T * s_next;
  advance(s, smoothing, T);
}

bool ReachingLaw::step_reaches_zero(const Eigen::Ref<const Eigen::VectorXd>& s,
                                    const Smoothing& smoothing, double T, bool implicit,
                                    Eigen::Ref<Eigen::VectorXd> work) const {
  if (implicit) return false;
  psi(s, smoothing, work);
  work.noalias() += Phi() * s;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if ((s(i) + T * work(i)) * s(i) > 0.0) return false;
  }
  return true;
}

void ReachingLaw::implicit_step(const Eigen::Ref<const Eigen::VectorXd>& /*s*/, double /*T*/,
                                Eigen::Ref<Eigen::VectorXd> /*s_next*/) {
  throw InvalidArgument("reaching law '" + name() + "' has no implicit discretization");
}

}  // namespace smc
