// Exponential reaching: s' = -k sgn s - q s.
#include <smc/core/component.h>
#include <smc/core/reaching_law.h>

#include "laws/diagonal_law.h"

namespace smc {

namespace {

constexpr const char* kName = "exponential";

}  // namespace

std::unique_ptr<ReachingLaw> make_exponential_reaching(const Eigen::VectorXd& k,
                                                       const Eigen::VectorXd& q) {
  check_positive(k, kName, "k", true);
  check_positive(q, kName, "q");
  if (k.size() != q.size()) throw ParameterError(kName, "q", "must have as many entries as k");
  return std::make_unique<detail::SwitchingRateLaw>(kName, k, -q);
}

namespace reaching_law {

const ReachingLawComponent& exponential_component() {
  static const ReachingLawComponent c{
      {kName,
       "s' = -k sgn s - q s (explicit: Gao's (1 - qT) s - kT sgn s; implicit: soft threshold)",
       {{"k",
         ParameterKind::kVector,
         "switching rate k >= 0: one number, or one per channel",
         "",
         std::nullopt,
         {ParameterKind::kScalar}},
        {"q",
         ParameterKind::kVector,
         "exponential rate q > 0: one number, or one per channel",
         "1/s",
         std::nullopt,
         {ParameterKind::kScalar}}},
       parameter_set({{"k", 1.0}, {"q", 2.0}})},
      [](const ParameterSet& p, Eigen::Index m) {
        return make_exponential_reaching(per_channel(p, kName, "k", m),
                                         per_channel(p, kName, "q", m));
      }};
  return c;
}

}  // namespace reaching_law

}  // namespace smc
