// Constant-rate reaching: s' = -k sgn s.
#include <smc/core/component.h>
#include <smc/core/reaching_law.h>

#include "laws/diagonal_law.h"

namespace smc {

namespace {

constexpr const char* kName = "constant_rate";

}  // namespace

std::unique_ptr<ReachingLaw> make_constant_rate_reaching(const Eigen::VectorXd& k) {
  check_positive(k, kName, "k");
  return std::make_unique<detail::SwitchingRateLaw>(kName, k, Eigen::VectorXd::Zero(k.size()));
}

namespace reaching_law {

const ReachingLawComponent& constant_rate_component() {
  static const ReachingLawComponent c{
      {kName,
       "s' = -k sgn s (implicit: the soft threshold at T k)",
       {{"k",
         ParameterKind::kVector,
         "rate k > 0: one number, or one per sliding variable",
         "",
         std::nullopt,
         {ParameterKind::kScalar}}},
       parameter_set({{"k", 1.0}})},
      [](const ParameterSet& p, Eigen::Index m) {
        return make_constant_rate_reaching(per_channel(p, kName, "k", m));
      }};
  return c;
}

}  // namespace reaching_law

}  // namespace smc
