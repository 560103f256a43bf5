#include <smc/linalg/schur.h>
#include <smc/surface_designer.h>
#include <Eigen/Eigenvalues>

namespace smc {

SurfaceDesigner::~SurfaceDesigner() = default;

Surface make_surface(const std::string& designer, const linalg::RegularForm& rf,
                     const Eigen::MatrixXd& K) {
  const Eigen::Index n = rf.n();
  const Eigen::Index m = rf.m();
  Surface surface;
  surface.designer = designer;
  surface.K = K;
  Eigen::MatrixXd KI(m, n);
  KI << K, Eigen::MatrixXd::Identity(m, m);
  surface.G = KI * rf.T;
  const Eigen::MatrixXd Lambda1 = rf.A11 - rf.A12 * K;
  surface.sliding_poles = linalg::sorted_by_real_part(Lambda1.eigenvalues());
  return surface;
}

}  // namespace smc
