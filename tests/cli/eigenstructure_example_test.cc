// The eigenstructure designer's shipped example, plants/linear/examples/es_aircraft_eigenstructure
// .toml, through `smc design --json` and `smc simulate`: the sliding poles are the requested
// ones, and each desired vector's projection onto its achievable subspace (computed here from
// the design's T and K by a complex LU kernel and a pivoted QR) is an eigenvector of the
// sliding motion.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <support/json_matrix.h>
#include <support/poles.h>
#include <support/run_command.h>
#include <complex>
#include <string>
#include "support/reference.h"

namespace smc {
namespace {

using Complex = std::complex<double>;
using ::testing::HasSubstr;

const std::string kExample =
    std::string(SMC_PLANTS_DIR) + "/linear/examples/es_aircraft_eigenstructure.toml";

Eigen::VectorXcd projection(const Eigen::MatrixXd& A11, const Eigen::MatrixXd& A12, Complex lambda,
                            const Eigen::VectorXcd& d) {
  const Eigen::Index r = A11.rows();
  Eigen::MatrixXcd M(r, r + A12.cols());
  M << lambda * Eigen::MatrixXcd::Identity(r, r) - A11.cast<Complex>(), A12.cast<Complex>();
  const Eigen::MatrixXcd Nv = test::ref::kernel(M).topRows(r);
  const Eigen::MatrixXcd Q = test::ref::range_basis(Nv, 1e-12);
  return Q * (Q.adjoint() * d);
}

TEST(EigenstructureExample, DesignsTheRequestedEigenstructure) {
  const test::CommandResult r = test::run_smc("design --json " + test::sh(kExample));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json got = nlohmann::json::parse(r.out);
  EXPECT_EQ(got["surface"]["designer"], "eigenstructure");
  Eigen::VectorXcd poles(3);
  poles << -2.0, Complex(-1, 1), Complex(-1, -1);
  EXPECT_LE(test::pole_error(poles, test::to_poles(got["sliding_poles"])), 1e-10);

  Eigen::MatrixXd A(5, 5), B(5, 2);
  A << 0.0, 0.0, 1.74, 0.08, 0.59, 0.0, -1.99, -13.41, -18.95, -3.6, 0.0, 1.0, -1.74, -0.08, -0.59,
      0.0, 0.0, 0.0, -20.0, 0.0, 0.0, 0.0, 0.0, 0.0, -20.0;
  B << 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 20.0;
  const Eigen::MatrixXd T = test::to_matrix(got["T"]);
  const Eigen::MatrixXd K = test::to_matrix(got["K"]);
  const Eigen::MatrixXd TAT = T * A * T.transpose();
  const Eigen::MatrixXd A11 = TAT.topLeftCorner(3, 3);
  const Eigen::MatrixXd A12 = TAT.topRightCorner(3, 2);
  const Eigen::MatrixXcd F = (A11 - A12 * K).cast<Complex>();
  // The example's vectors: e1 for -2, e2 + j e3 for -1 + 1j.
  const Eigen::VectorXcd d1 = Eigen::Vector3cd(1.0, 0.0, 0.0);
  const Eigen::VectorXcd d2 = Eigen::Vector3cd(0.0, 1.0, Complex(0.0, 1.0));
  for (const auto& [lambda, d] : {std::pair{poles(0), d1}, std::pair{poles(1), d2}}) {
    const Eigen::VectorXcd p = projection(A11, A12, lambda, d);
    EXPECT_LE((F * p - lambda * p).norm() / (F.norm() * p.norm()), 1e-10) << lambda;
  }
  EXPECT_LT(got["surface"]["diagnostics"]["max_eigen_residual"].get<double>(), 1e-12);
}

TEST(EigenstructureExample, Simulates) {
  test::TempDir tmp;
  const test::CommandResult r =
      test::run_smc("simulate " + test::sh(kExample) + " --out " + test::sh(tmp.path() / "o"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("completed, settled"));
}

}  // namespace
}  // namespace smc
