// Tests of PolePlacementDesigner on hand-built regular forms (no dependency on regular_form()).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/designers/pole_placement.h>
#include <support/expect.h>
#include <support/poles.h>
#include <support/random.h>
#include <algorithm>
#include <complex>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>
#include "support/reference.h"

namespace {
namespace pole_placement_designer_test {

using smc::test::message_of;
using smc::test::pole_error;
using smc::test::randn;

using Complex = std::complex<double>;
using Eigen::Index;
using smc::DesignError;
using smc::InvalidArgument;
using smc::PolePlacementDesigner;
using smc::Surface;
using smc::linalg::RegularForm;
using ::testing::HasSubstr;

// A regular form with the given orthogonal T and random blocks; B2 upper triangular.
RegularForm make_form(std::mt19937& gen, Index n, Index m, const Eigen::MatrixXd& T) {
  RegularForm rf;
  rf.T = T;
  rf.A11 = randn(gen, n - m, n - m);
  rf.A12 = randn(gen, n - m, m);
  rf.A21 = randn(gen, m, n - m);
  rf.A22 = randn(gen, m, m);
  rf.B2 = randn(gen, m, m).triangularView<Eigen::Upper>();
  rf.B2.diagonal().array() += 3.0;  // safely nonsingular
  return rf;
}

RegularForm make_form(std::mt19937& gen, Index n, Index m) {
  return make_form(gen, n, m, Eigen::MatrixXd::Identity(n, n));
}

std::optional<double> diagnostic(const Surface& s, const std::string& name) {
  for (const auto& [key, value] : s.diagnostics) {
    if (key == name) return value;
  }
  return std::nullopt;
}

// The invariants of any pole-placement surface: the sliding poles, computed here from A11 − A12 K,
// are the requested ones, and G = [K I] T with G B = B2 for B = Tᵀ [0; B2].
void expect_surface(const RegularForm& rf, const Eigen::VectorXcd& poles, const Surface& s) {
  const Index n = rf.n();
  const Index m = rf.m();
  EXPECT_EQ(s.designer, "pole_placement");
  ASSERT_EQ(s.K.rows(), m);
  ASSERT_EQ(s.K.cols(), n - m);
  const Eigen::MatrixXd closed = rf.A11 - rf.A12 * s.K;
  EXPECT_LE(pole_error(poles, smc::test::ref::eigenvalues(closed)), 1e-8);
  EXPECT_LE(pole_error(poles, s.sliding_poles), 1e-8);
  Eigen::MatrixXd KI(m, n);
  KI << s.K, Eigen::MatrixXd::Identity(m, m);
  EXPECT_LE((s.G - KI * rf.T).norm(), 1e-12 * std::max(1.0, s.G.norm()));
  Eigen::MatrixXd TB = Eigen::MatrixXd::Zero(n, m);
  TB.bottomRows(m) = rf.B2;
  const Eigen::MatrixXd B = rf.T.transpose() * TB;
  EXPECT_LE((s.G * B - rf.B2).norm(), 1e-12 * std::max(1.0, s.G.norm()) * rf.B2.norm());
  const auto error = diagnostic(s, "max_pole_error");
  ASSERT_TRUE(error.has_value());
  EXPECT_LE(*error, 1e-8);
  const auto condition = diagnostic(s, "eigenvector_condition");
  ASSERT_TRUE(condition.has_value());
  EXPECT_GE(*condition, 1.0 - 1e-12);
  ASSERT_TRUE(diagnostic(s, "a12_rank").has_value());
}

TEST(PolePlacementDesignerTest, SlidingPolesAreTheRequestedOnes) {
  std::mt19937 gen(1);
  const RegularForm rf = make_form(gen, 6, 2);
  Eigen::VectorXcd poles(4);
  poles << Complex(-1, 1), -2.0, Complex(-1, -1), -3.0;
  const PolePlacementDesigner designer(poles);
  EXPECT_EQ(designer.name(), "pole_placement");
  const Surface s = designer.design(rf);
  expect_surface(rf, poles, s);
  EXPECT_EQ(*diagnostic(s, "a12_rank"), 2.0);
  EXPECT_TRUE(s.notes.empty());
  for (Index i = 1; i < s.sliding_poles.size(); ++i) {
    EXPECT_LE(s.sliding_poles(i - 1).real(), s.sliding_poles(i).real());
  }
}

TEST(PolePlacementDesignerTest, RotatedCoordinatesKeepGBEqualB2) {
  struct Size {
    Index n, m;
  };
  unsigned seed = 20;
  for (const Size size : {Size{4, 1}, Size{6, 3}, Size{8, 2}, Size{10, 4}, Size{12, 3}}) {
    std::mt19937 gen(++seed);
    const Index n = size.n;
    const Index m = size.m;
    const Eigen::MatrixXd T = smc::test::ref::orthogonal_factor(randn(gen, n, n));
    const RegularForm rf = make_form(gen, n, m, T);
    Eigen::VectorXcd poles(n - m);
    for (Index k = 0; k < n - m; ++k) poles(k) = -1.0 - 0.7 * static_cast<double>(k);
    SCOPED_TRACE("n = " + std::to_string(n) + ", m = " + std::to_string(m));
    expect_surface(rf, poles, PolePlacementDesigner(poles).design(rf));
  }
}

TEST(PolePlacementDesignerTest, RepeatedSlidingPoleUpToRankA12) {
  std::mt19937 gen(3);
  const RegularForm rf = make_form(gen, 7, 3);
  Eigen::VectorXcd poles(4);
  poles << -2.0, -2.0, -2.0, -5.0;
  expect_surface(rf, poles, PolePlacementDesigner(poles).design(rf));
}

// A12 = u vᵀ has rank 1 with m = 2: only one virtual input direction exists.
TEST(PolePlacementDesignerTest, RankDeficientA12IsPlacedInItsRange) {
  std::mt19937 gen(4);
  RegularForm rf = make_form(gen, 6, 2);
  rf.A12 = randn(gen, 4, 1) * randn(gen, 1, 2);
  Eigen::VectorXcd poles(4);
  poles << -1.0, -2.0, Complex(-1.5, 0.5), Complex(-1.5, -0.5);
  const Surface s = PolePlacementDesigner(poles).design(rf);
  expect_surface(rf, poles, s);
  EXPECT_EQ(*diagnostic(s, "a12_rank"), 1.0);
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_THAT(s.notes[0], HasSubstr("A12 has rank 1 < m = 2"));
  // K = V_r K_r: its columns lie in the row space of A12 (span of v).
  const Eigen::MatrixXd v = rf.A12.row(0).transpose().normalized();
  EXPECT_LE((s.K - v * (v.transpose() * s.K)).norm(), 1e-10 * s.K.norm());

  // With one virtual input a sliding pole may not repeat.
  Eigen::VectorXcd repeated = poles;
  repeated(1) = -1.0;
  EXPECT_THAT(message_of([&] { PolePlacementDesigner(repeated).design(rf); }),
              HasSubstr("rank A12 = 1"));
}

TEST(PolePlacementDesignerTest, ConstructorRejectsBadPoles) {
  Eigen::VectorXcd poles(2);
  poles << -1.0, std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(PolePlacementDesigner{poles}, InvalidArgument);
  EXPECT_THAT(message_of([&] { PolePlacementDesigner{poles}; }), HasSubstr("NaN or infinite"));
  poles << Complex(-1, 1), Complex(-1, 2);
  EXPECT_THAT(message_of([&] { PolePlacementDesigner{poles}; }),
              HasSubstr("pole -1 + 1j has no conjugate partner -1 - 1j"));
  poles << -1.0, 0.0;
  EXPECT_THAT(message_of([&] { PolePlacementDesigner{poles}; }),
              HasSubstr("pole 0 is not in the open left half plane"));
  poles << Complex(0.5, 1), Complex(0.5, -1);
  EXPECT_THAT(message_of([&] { PolePlacementDesigner{poles}; }), HasSubstr("open left half plane"));
}

TEST(PolePlacementDesignerTest, DesignRejectsWrongPoleCount) {
  std::mt19937 gen(5);
  const RegularForm rf = make_form(gen, 5, 2);
  Eigen::VectorXcd poles(2);
  poles << -1.0, -2.0;
  EXPECT_THROW(PolePlacementDesigner(poles).design(rf), InvalidArgument);
  EXPECT_THAT(message_of([&] { PolePlacementDesigner(poles).design(rf); }),
              HasSubstr("n - m = 3 sliding poles"));
}

TEST(PolePlacementDesignerTest, UncontrollableReducedPairThrowsDesignError) {
  std::mt19937 gen(6);
  RegularForm rf = make_form(gen, 5, 2);
  // A decoupled mode of A11 at −0.25 that A12 does not reach.
  rf.A11.row(2).setZero();
  rf.A11.col(2).setZero();
  rf.A11(2, 2) = -0.25;
  rf.A12.row(2).setZero();
  Eigen::VectorXcd poles(3);
  poles << -1.0, -2.0, -3.0;
  EXPECT_THROW(PolePlacementDesigner(poles).design(rf), DesignError);
  EXPECT_THAT(message_of([&] { PolePlacementDesigner(poles).design(rf); }), HasSubstr("-0.25"));
}

TEST(PolePlacementDesignerTest, ZeroA12ThrowsDesignError) {
  std::mt19937 gen(7);
  RegularForm rf = make_form(gen, 4, 2);
  rf.A12.setZero();
  Eigen::VectorXcd poles(2);
  poles << -1.0, -2.0;
  EXPECT_THROW(PolePlacementDesigner(poles).design(rf), DesignError);
}

}  // namespace pole_placement_designer_test
}  // namespace
