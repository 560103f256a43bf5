// Exponential reaching: s' = -k sgn s - q s.
#include <smc/core/component.h>
#include <smc/core/reaching_law.h>

#include "laws/diagonal_law.h"

namespace smc {

namespace {

constexpr const char* kName = "exponential";

class Exponential final : public detail::DiagonalLaw {
 public:
  Exponential(const Eigen::VectorXd& k, const Eigen::VectorXd& q) : DiagonalLaw(-q), k_(k) {}
  std::string name() const override { return kName; }
  void psi(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
           Eigen::Ref<Eigen::VectorXd> psi) const override {
    for (Eigen::Index i = 0; i < s.size(); ++i) psi(i) = -k_(i) * smoothing.sign(s(i));
  }

 private:
  Eigen::VectorXd k_;
};

}  // namespace

std::unique_ptr<ReachingLaw> make_exponential_reaching(const Eigen::VectorXd& k,
                                                       const Eigen::VectorXd& q) {
  check_positive(k, kName, "k", true);
  check_positive(q, kName, "q");
  if (k.size() != q.size()) throw ParameterError(kName, "q", "must have as many entries as k");
  return std::make_unique<Exponential>(k, q);
}

namespace reaching_law {

const ReachingLawComponent& exponential_component() {
  static const ReachingLawComponent c{{kName,
                                       "s' = -k sgn s - q s",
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
                                         {ParameterKind::kScalar}}}},
                                      [](const ParameterSet& p, Eigen::Index m) {
                                        return make_exponential_reaching(
                                            per_channel(p, kName, "k", m),
                                            per_channel(p, kName, "q", m));
                                      }};
  return c;
}

}  // namespace reaching_law

}  // namespace smc
