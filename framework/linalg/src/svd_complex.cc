#include <smc/linalg/svd.h>

#include "svd_detail.h"

namespace smc::linalg {

Eigen::VectorXd singular_values(const Eigen::MatrixXcd& M) {
  return detail::values(M, "singular_values");
}

}  // namespace smc::linalg
