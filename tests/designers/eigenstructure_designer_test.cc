// Tests of EigenstructureDesigner: the sliding poles, the assigned eigenvectors against an
// independent projection (complex LU kernel and pivoted QR, not the designer's real SVD), the
// pole-placement round trip, the MIMO aircraft plants, and the refusals.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/parameters.h>
#include <smc/designers/designers.h>
#include <smc/designers/eigenstructure.h>
#include <smc/designers/pole_placement.h>
#include <smc/linalg/regular_form.h>
#include <support/poles.h>
#include <support/random.h>
#include <algorithm>
#include <complex>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>
#include "support/aircraft_model.h"
#include "support/reference.h"

namespace {
namespace eigenstructure_designer_test {

using Complex = std::complex<double>;
using Eigen::Index;
using smc::EigenstructureDesigner;
using smc::ParameterError;
using smc::Surface;
using smc::linalg::RegularForm;
using smc::test::pole_error;
using smc::test::randn;
using ::testing::HasSubstr;

RegularForm make_form(std::mt19937& gen, Index n, Index m) {
  RegularForm rf;
  rf.T = Eigen::MatrixXd::Identity(n, n);
  rf.A11 = randn(gen, n - m, n - m);
  rf.A12 = randn(gen, n - m, m);
  rf.A21 = randn(gen, m, n - m);
  rf.A22 = randn(gen, m, m);
  rf.B2 = Eigen::MatrixXd::Identity(m, m) * 2.0;
  return rf;
}

// The orthogonal projection of d onto the achievable eigenvectors for λ, computed here with a
// different method from the designer's: the complex kernel of [λI − A11, A12] by full-pivot LU,
// its first n − m rows, and a column-pivoted QR of those for an orthonormal basis of their range.
Eigen::VectorXcd projection(const RegularForm& rf, Complex lambda, const Eigen::VectorXcd& d) {
  const Index r = rf.A11.rows();
  const Index m = rf.A12.cols();
  Eigen::MatrixXcd M(r, r + m);
  M << lambda * Eigen::MatrixXcd::Identity(r, r) - rf.A11.cast<Complex>(), rf.A12.cast<Complex>();
  const Eigen::MatrixXcd kernel = smc::test::ref::kernel(M);
  const Eigen::MatrixXcd Nv = kernel.topRows(r);
  const Eigen::MatrixXcd Q = smc::test::ref::range_basis(Nv, 1e-12);
  return Q * (Q.adjoint() * d);
}

// The desired vectors as complex columns: v^d_i, and for a pair (i, i+1) Re + j Im, conjugated.
Eigen::MatrixXcd desired_complex(const Eigen::VectorXcd& poles, const Eigen::MatrixXd& vectors) {
  Eigen::MatrixXcd D = vectors.cast<Complex>();
  for (Index i = 0; i < poles.size(); ++i) {
    if (poles(i).imag() == 0.0) continue;
    D.col(i) = vectors.col(i).cast<Complex>() + Complex(0, 1) * vectors.col(i + 1).cast<Complex>();
    D.col(i + 1) = D.col(i).conjugate();
    ++i;
  }
  return D;
}

// Requirements (1) and (2) for any plant: the poles, and each assigned vector is the
// independent projection of its desired one (1e-10 relative) and an eigenvector of the closed loop.
void expect_assignment(const RegularForm& rf, const Eigen::VectorXcd& poles,
                       const Eigen::MatrixXd& vectors) {
  const EigenstructureDesigner designer(poles, vectors);
  const smc::Eigenstructure e = designer.assign(rf);
  const Surface s = designer.design(rf);
  EXPECT_EQ(s.designer, "eigenstructure");
  EXPECT_LE((s.K - e.K).norm(), 0.0);
  const Eigen::MatrixXd F = rf.A11 - rf.A12 * e.K;
  EXPECT_LE(pole_error(poles, s.sliding_poles), 1e-10);
  EXPECT_LE(pole_error(poles, smc::test::ref::eigenvalues(F)), 1e-10);
  const Eigen::MatrixXcd D = desired_complex(poles, vectors);
  const double scale = std::max(1.0, F.norm());
  double worst_projection = 0.0;
  double worst_residual = 0.0;
  for (Index i = 0; i < poles.size(); ++i) {
    const Eigen::VectorXcd p = projection(rf, poles(i), D.col(i));
    const double err = (e.V.col(i) - p).norm() / p.norm();
    EXPECT_LE(err, 1e-10) << "pole " << i;
    worst_projection = std::max(worst_projection, err);
    // The test's projection p is itself an eigenvector of A11 − A12 K for λ_i.
    const double res = (F.cast<Complex>() * p - poles(i) * p).norm() / (scale * p.norm());
    EXPECT_LE(res, 1e-10) << "pole " << i;
    worst_residual = std::max(worst_residual, res);
    // (λI − A11 + A12 K) v = 0 for the designer's own v, and K v = w.
    const Eigen::VectorXcd v = e.V.col(i);
    EXPECT_LE((poles(i) * v - F.cast<Complex>() * v).norm() / (scale * v.norm()), 1e-10);
    EXPECT_LE(
        (e.K.cast<Complex>() * v - e.W.col(i)).norm() / (std::max(1.0, e.K.norm()) * v.norm()),
        1e-10);
  }
  std::printf("eigenstructure n-m = %d, m = %d: projection error %.2e, eigen residual %.2e\n",
              static_cast<int>(rf.A11.rows()), static_cast<int>(rf.A12.cols()), worst_projection,
              worst_residual);
}

Eigen::VectorXcd mixed_poles() {
  Eigen::VectorXcd poles(4);
  poles << -2.0, Complex(-1, 1.5), Complex(-1, -1.5), -3.5;
  return poles;
}

TEST(EigenstructureDesignerTest, PolesAndProjectedVectorsOnRandomForms) {
  std::mt19937 gen(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Index m = 1 + trial % 3;
    const RegularForm rf = make_form(gen, 4 + m, m);
    expect_assignment(rf, mixed_poles(), randn(gen, 4, 4));
  }
}

TEST(EigenstructureDesignerTest, SingleInputReachesEveryPoleWithTheOnlyVectorItHas) {
  // m = 1: each achievable subspace is a line, so any desired vector not orthogonal to it
  // projects onto the same direction and K is the pole-placement one.
  std::mt19937 gen(3);
  const RegularForm rf = make_form(gen, 4, 1);
  Eigen::VectorXcd poles(3);
  poles << -1.0, -2.0, -3.0;
  expect_assignment(rf, poles, Eigen::MatrixXd::Identity(3, 3) + 0.1 * randn(gen, 3, 3));
  const Surface s =
      EigenstructureDesigner(poles, Eigen::MatrixXd::Identity(3, 3) + 0.1 * randn(gen, 3, 3))
          .design(rf);
  const Surface placed = smc::PolePlacementDesigner(poles).design(rf);
  EXPECT_LE((s.K - placed.K).norm(), 1e-10 * placed.K.norm());
}

// (3) Vectors that are achievable exactly, the eigenvectors of a pole-placement design: the
// designer finds them unchanged and reproduces K.
TEST(EigenstructureDesignerTest, ReproducesAPolePlacementDesignFromItsEigenvectors) {
  std::mt19937 gen(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Index m = 2 + trial % 2;
    const RegularForm rf = make_form(gen, 4 + m, m);
    const Surface placed = smc::PolePlacementDesigner(mixed_poles()).design(rf);
    const smc::test::ref::EigenDecomposition es =
        smc::test::ref::eigen_decomposition(rf.A11 - rf.A12 * placed.K);
    std::vector<Complex> poles;
    Eigen::MatrixXd vectors(4, 4);
    Index col = 0;
    for (Index i = 0; i < 4; ++i) {
      const Complex l = es.values(i);
      if (l.imag() < 0.0) continue;
      poles.push_back(l);
      vectors.col(col++) = es.vectors.col(i).real();
      if (l.imag() > 0.0) {
        poles.push_back(std::conj(l));
        vectors.col(col++) = es.vectors.col(i).imag();
      }
    }
    ASSERT_EQ(col, 4);
    const Eigen::VectorXcd p = Eigen::Map<Eigen::VectorXcd>(poles.data(), 4);
    const EigenstructureDesigner designer(p, vectors);
    const smc::Eigenstructure e = designer.assign(rf);
    EXPECT_LE(e.max_distance, 1e-10);
    EXPECT_LE((e.K - placed.K).norm(), 1e-10 * placed.K.norm()) << "trial " << trial;
    expect_assignment(rf, p, vectors);
  }
}

// (4) The Edwards-Spurgeon aircraft (plants/linear/examples/es_aircraft.toml) and the paper's.
TEST(EigenstructureDesignerTest, TheEdwardsSpurgeonAircraft) {
  Eigen::MatrixXd A(5, 5), B(5, 2);
  A << 0.0, 0.0, 1.74, 0.08, 0.59, 0.0, -1.99, -13.41, -18.95, -3.6, 0.0, 1.0, -1.74, -0.08, -0.59,
      0.0, 0.0, 0.0, -20.0, 0.0, 0.0, 0.0, 0.0, 0.0, -20.0;
  B << 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 20.0;
  const RegularForm rf = smc::linalg::regular_form(A, B);
  Eigen::VectorXcd poles(3);
  poles << -2.0, Complex(-1, 1), Complex(-1, -1);
  expect_assignment(rf, poles, Eigen::MatrixXd::Identity(3, 3));
  Eigen::MatrixXd other(3, 3);
  other << 1.0, 0.5, 0.0, 0.0, 1.0, 1.0, 0.3, 0.0, -1.0;
  expect_assignment(rf, poles, other);
}

TEST(EigenstructureDesignerTest, ThePapersAircraft) {
  const smc::LinearModel model = smc::test::aircraft_model();
  const RegularForm rf = smc::linalg::regular_form(model.A, model.B);
  ASSERT_EQ(rf.A11.rows(), 6);
  Eigen::VectorXcd poles(6);
  poles << Complex(-0.8, 0.6), Complex(-0.8, -0.6), -1.0, -1.5, Complex(-2.0, 1.0),
      Complex(-2.0, -1.0);
  std::mt19937 gen(5);
  expect_assignment(rf, poles, Eigen::MatrixXd::Identity(6, 6));
  expect_assignment(rf, poles, randn(gen, 6, 6));
}

// Through the registry, as `smc design` builds it: a [re, im] entry is a pair.
TEST(EigenstructureDesignerTest, TheComponentExpandsPairs) {
  const auto& c = smc::find_component(smc::surface_designers(), "eigenstructure", "designer");
  smc::LinearModel model;
  model.A = Eigen::MatrixXd::Zero(5, 5);
  model.A.topRightCorner(4, 4) = Eigen::MatrixXd::Identity(4, 4);
  model.B = Eigen::MatrixXd::Zero(5, 2);
  model.B(3, 0) = model.B(4, 1) = 1.0;
  smc::ParameterSet p;
  Eigen::VectorXcd given(2);
  given << -2.0, Complex(-1, 1);
  p.set("poles", given);
  p.set("vectors", Eigen::MatrixXd(Eigen::MatrixXd::Identity(3, 3)));
  const auto designer = c.build(p, model);
  const Surface s = designer->design(smc::linalg::regular_form(model.A, model.B));
  Eigen::VectorXcd want(3);
  want << -2.0, Complex(-1, 1), Complex(-1, -1);
  EXPECT_LE(pole_error(want, s.sliding_poles), 1e-10);
}

std::string refusal(const std::function<void()>& f, const std::string& parameter) {
  try {
    f();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.component(), "eigenstructure");
    EXPECT_EQ(e.parameter(), parameter) << e.what();
    return e.detail();
  }
  ADD_FAILURE() << "no ParameterError for " << parameter;
  return {};
}

// (5) Each bad input names its parameter.
TEST(EigenstructureDesignerTest, BadInputsNameTheirParameter) {
  std::mt19937 gen(2);
  const RegularForm rf = make_form(gen, 5, 2);
  const Eigen::MatrixXd I3 = Eigen::MatrixXd::Identity(3, 3);
  Eigen::VectorXcd three(3);
  three << -1.0, -2.0, -3.0;
  Eigen::VectorXcd two(2);
  two << -1.0, -2.0;
  EXPECT_THAT(
      refusal([&] { (void)EigenstructureDesigner(two, I3.leftCols(2)).design(rf); }, "poles"),
      HasSubstr("n - m = 3 sliding poles"));
  Eigen::VectorXcd unstable = three;
  unstable(1) = 0.5;
  EXPECT_THAT(refusal([&] { EigenstructureDesigner(unstable, I3); }, "poles"),
              HasSubstr("open left half plane"));
  Eigen::VectorXcd unpaired = three;
  unpaired(0) = Complex(-1, 1);
  EXPECT_THAT(refusal([&] { EigenstructureDesigner(unpaired, I3); }, "poles"),
              HasSubstr("conjugate"));
  Eigen::VectorXcd nan_pole = three;
  nan_pole(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(refusal([&] { EigenstructureDesigner(nan_pole, I3); }, "poles"), HasSubstr("NaN"));
  Eigen::MatrixXd nan_vec = I3;
  nan_vec(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(refusal([&] { EigenstructureDesigner(three, nan_vec); }, "vectors"),
              HasSubstr("NaN or infinite"));
  EXPECT_THAT(refusal([&] { EigenstructureDesigner(three, I3.leftCols(2)); }, "vectors"),
              HasSubstr("one column per sliding pole"));
  EXPECT_THAT(
      refusal(
          [&] { (void)EigenstructureDesigner(three, Eigen::MatrixXd::Identity(4, 3)).design(rf); },
          "vectors"),
      HasSubstr("3x3"));
  Eigen::MatrixXd zero = I3;
  zero.col(2).setZero();
  EXPECT_THAT(refusal([&] { EigenstructureDesigner(three, zero); }, "vectors"),
              HasSubstr("column 3 is zero"));
  // Two poles equal and the same desired vector: the projections coincide, V is singular.
  Eigen::VectorXcd repeated(3);
  repeated << -1.0, -1.0, -2.0;
  Eigen::MatrixXd same = I3;
  same.col(1) = same.col(0);
  EXPECT_THAT(refusal([&] { (void)EigenstructureDesigner(repeated, same).design(rf); }, "vectors"),
              HasSubstr("linearly dependent"));
  // Through the component: sizes checked against the plant before construction.
  const auto& c = smc::find_component(smc::surface_designers(), "eigenstructure", "designer");
  smc::LinearModel model;
  model.A = Eigen::MatrixXd::Zero(3, 3);
  model.B = Eigen::MatrixXd::Zero(3, 1);
  model.B(2, 0) = 1.0;
  smc::ParameterSet p;
  p.set("poles", Eigen::VectorXd(Eigen::Vector2d(-1.0, -2.0)));
  p.set("vectors", Eigen::MatrixXd(Eigen::MatrixXd::Identity(3, 2)));
  EXPECT_THAT(refusal([&] { (void)c.build(p, model); }, "vectors"), HasSubstr("2x2"));
  p.set("poles", Eigen::VectorXd(Eigen::Vector3d(-1.0, -2.0, -3.0)));
  EXPECT_THAT(refusal([&] { (void)c.build(p, model); }, "poles"), HasSubstr("n - m = 2"));
}

}  // namespace eigenstructure_designer_test
}  // namespace
