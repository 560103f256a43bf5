#include <smc/core/law_design.h>
#include <smc/core/reaching_law.h>

namespace smc {

LawDesign ReachingLaw::design(const LawDesignContext& /*context*/) const {
  LawDesign d;
  d.formula = "s' = Phi s + psi(s), u = L x + (G B)^-1 psi(s)";
  d.matrices = {{"Phi", "Phi", Phi(), TermAxis::kSliding, TermAxis::kSliding, false}};
  return d;
}

}  // namespace smc
