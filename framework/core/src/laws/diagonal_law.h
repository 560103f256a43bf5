#pragma once
// Base for the reaching laws whose linear part Φ is diagonal (often zero).

#include <smc/core/reaching_law.h>
#include <Eigen/Core>

namespace smc::detail {

class DiagonalLaw : public ReachingLaw {
 public:
  explicit DiagonalLaw(const Eigen::VectorXd& phi) : phi_(phi.asDiagonal()) {}
  Eigen::Index size() const override { return phi_.rows(); }
  const Eigen::MatrixXd& Phi() const override { return phi_; }

 private:
  Eigen::MatrixXd phi_;
};

}  // namespace smc::detail
