#include <smc/base/error.h>
#include <smc/core/surface_designer.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/schur.h>
#include <string>

namespace smc {

SurfaceDesigner::~SurfaceDesigner() = default;

Surface SurfaceDesigner::design_discrete(const linalg::RegularForm& /*rf*/, double /*T*/) const {
  throw ParameterError("surface", "domain",
                       "\"discrete\": the '" + name() +
                           "' designer has no discrete-time design; use lqr or pole_placement, "
                           "or remove domain");
}

namespace {

Surface surface_of(const std::string& designer, const linalg::RegularForm& rf,
                   const Eigen::MatrixXd& K) {
  const Eigen::Index n = rf.n();
  const Eigen::Index m = rf.m();
  Surface surface;
  surface.designer = designer;
  surface.K = K;
  Eigen::MatrixXd KI(m, n);
  KI << K, Eigen::MatrixXd::Identity(m, m);
  surface.G = KI * rf.T;
  return surface;
}

}  // namespace

Surface make_surface(const std::string& designer, const linalg::RegularForm& rf,
                     const Eigen::MatrixXd& K) {
  Surface surface = surface_of(designer, rf, K);
  const Eigen::MatrixXd Lambda1 = rf.A11 - rf.A12 * K;
  surface.sliding_poles = linalg::sorted_by_real_part(linalg::eigenvalues(Lambda1));
  return surface;
}

Surface make_surface(const std::string& designer, const linalg::RegularForm& rf,
                     const Eigen::MatrixXd& K, const Eigen::VectorXcd& sliding_poles) {
  if (sliding_poles.size() != rf.n() - rf.m()) {
    throw InvalidArgument("make_surface: " + std::to_string(sliding_poles.size()) +
                          " sliding poles given for a reduced system of order " +
                          std::to_string(rf.n() - rf.m()));
  }
  Surface surface = surface_of(designer, rf, K);
  surface.sliding_poles = linalg::sorted_by_real_part(sliding_poles);
  return surface;
}

}  // namespace smc
