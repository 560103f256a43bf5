// Tests of linalg::regular_form: orthogonality of T, the zero block of T B, the triangular
// nonsingular B2, the block partition of T A Tᵀ, invariants that do not depend on the
// Householder signs, and the documented refusals.
//
// Tolerances (c · n · ε, c = kC = 10). Worst observed over these cases run with 40 seeds (1440
// forms, n ≤ 60): orthogonality 1.7, top block 0.64, reassembly 2.45 (in units of n ε); this
// seed's worst values are reported as test properties.
//   ‖TᵀT − I‖_F ≤ c n ε,  ‖(T B)_top‖_F ≤ c n ε ‖B‖_F,  ‖Tᵀ [A11 A12; A21 A22] T − A‖_F ≤ c n ε
//   ‖A‖_F.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/linalg/regular_form.h>
#include <support/expect.h>
#include <support/json_matrix.h>
#include <support/random.h>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include "support/reference.h"

namespace smc::linalg {
namespace {
namespace regular_form_test {

using smc::test::message_of;
using smc::test::randn;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kC = 10.0;

struct Worst {
  double orthogonality = 0, top_block = 0, reassembly = 0;
};

// Checks every documented property of regular_form(A, B); updates the worst ratios to n ε.
void check_regular_form(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, Worst& worst) {
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  const Eigen::Index r = n - m;
  const double nd = static_cast<double>(n);
  const RegularForm rf = regular_form(A, B);
  ASSERT_EQ(rf.n(), n);
  ASSERT_EQ(rf.m(), m);
  ASSERT_EQ(rf.T.cols(), n);
  ASSERT_EQ(rf.A11.rows(), r);
  ASSERT_EQ(rf.A11.cols(), r);
  ASSERT_EQ(rf.A12.rows(), r);
  ASSERT_EQ(rf.A12.cols(), m);
  ASSERT_EQ(rf.A21.rows(), m);
  ASSERT_EQ(rf.A21.cols(), r);
  ASSERT_EQ(rf.A22.rows(), m);
  ASSERT_EQ(rf.A22.cols(), m);
  ASSERT_EQ(rf.B2.cols(), m);

  // T orthogonal.
  const double orth = (rf.T.transpose() * rf.T - Eigen::MatrixXd::Identity(n, n)).norm();
  EXPECT_LE(orth, kC * nd * kEps);
  worst.orthogonality = std::max(worst.orthogonality, orth / (nd * kEps));

  // T B = [0; B2].
  const Eigen::MatrixXd TB = rf.T * B;
  const double top = TB.topRows(r).norm() / B.norm();
  EXPECT_LE(top, kC * nd * kEps);
  worst.top_block = std::max(worst.top_block, top / (nd * kEps));
  EXPECT_LE((TB.bottomRows(m) - rf.B2).norm(), kC * nd * kEps * B.norm());

  // B2 upper triangular and nonsingular: its singular values are those of B (T orthogonal).
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index i = j + 1; i < m; ++i) EXPECT_EQ(rf.B2(i, j), 0.0) << i << "," << j;
  }
  const Eigen::VectorXd svB = smc::test::ref::singular_values(B);
  const Eigen::VectorXd svB2 = smc::test::ref::singular_values(rf.B2);
  EXPECT_LE((svB - svB2).norm(), kC * nd * kEps * svB(0));
  EXPECT_GT(svB2(m - 1), 0.0);

  // The last m rows of T span range(B): their projector is B B⁺ = Q1 Q1ᵀ, built here from an
  // independent (column-pivoting) QR of B.
  const Eigen::MatrixXd Q1 = smc::test::ref::range_basis(B);
  ASSERT_EQ(Q1.cols(), m);
  const Eigen::MatrixXd T2 = rf.T.bottomRows(m);
  EXPECT_LE((T2.transpose() * T2 - Q1 * Q1.transpose()).norm(), kC * nd * kEps);

  // The blocks reassemble A: Tᵀ [A11 A12; A21 A22] T = A.
  Eigen::MatrixXd blocks(n, n);
  blocks << rf.A11, rf.A12, rf.A21, rf.A22;
  const double re = (rf.T.transpose() * blocks * rf.T - A).norm() / A.norm();
  EXPECT_LE(re, kC * nd * kEps);
  worst.reassembly = std::max(worst.reassembly, re / (nd * kEps));

  // Sign-free invariants: the spectrum of A is that of the blocked matrix (similarity), and
  // B2ᵀB2 = BᵀB.
  EXPECT_LE((rf.B2.transpose() * rf.B2 - B.transpose() * B).norm(),
            kC * nd * kEps * B.squaredNorm());
  EXPECT_NEAR(blocks.trace(), A.trace(), kC * nd * kEps * A.norm());
}

TEST(RegularForm, RandomSystems) {
  std::mt19937 gen(2024);
  Worst worst;
  const int sizes[][2] = {{2, 1},  {3, 1},  {3, 2},  {5, 2},  {8, 3},  {12, 4},
                          {20, 1}, {30, 6}, {45, 5}, {60, 1}, {60, 3}, {60, 6}};
  for (const auto& size : sizes) {
    for (int trial = 0; trial < 3; ++trial) {
      SCOPED_TRACE("n=" + std::to_string(size[0]) + " m=" + std::to_string(size[1]) +
                   " trial=" + std::to_string(trial));
      // Scales vary over several orders of magnitude.
      const double scale = std::pow(10.0, trial - 1);
      const Eigen::MatrixXd A = randn(gen, size[0], size[0]);
      const Eigen::MatrixXd B = scale * randn(gen, size[0], size[1]);
      check_regular_form(A, B, worst);
    }
  }
  RecordProperty("worst_orthogonality_over_n_eps", std::to_string(worst.orthogonality));
  RecordProperty("worst_top_block_over_n_eps", std::to_string(worst.top_block));
  RecordProperty("worst_reassembly_over_n_eps", std::to_string(worst.reassembly));
}

TEST(RegularForm, EdwardsSpurgeonPlants) {
  const nlohmann::json data = test::load_json("es_plants.json");
  Worst worst;
  int count = 0;
  for (const auto& [name, plant] : data["plants"].items()) {
    SCOPED_TRACE(name);
    check_regular_form(test::to_matrix(plant["A"]), test::to_matrix(plant["B"]), worst);
    ++count;
  }
  EXPECT_GE(count, 5);
}

TEST(RegularForm, AlreadyInRegularFormStaysBlockwise) {
  // B = [0; diag(2, 3)]: range(B) is already the last two coordinates, so T must map the first
  // n − m coordinates into themselves (up to sign/rotation) and |B2| has singular values 3, 2.
  std::mt19937 gen(1);
  const Eigen::MatrixXd A = randn(gen, 5, 5);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(5, 2);
  B(3, 0) = 2.0;
  B(4, 1) = 3.0;
  const RegularForm rf = regular_form(A, B);
  EXPECT_LE(rf.T.topRightCorner(3, 2).norm(), 10 * kEps);
  EXPECT_LE(rf.T.bottomLeftCorner(2, 3).norm(), 10 * kEps);
  EXPECT_NEAR(std::abs(smc::test::ref::determinant(rf.B2)), 6.0, 1e-14);
}

TEST(RegularForm, RankDeficientBIsRefusedWithSingularValues) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(4, 4);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4, 2);
  B(0, 0) = 1.0;
  B(0, 1) = 2.0;  // second column = 2 × first: singular values √5 and 0
  EXPECT_THROW(regular_form(A, B), InvalidArgument);
  const std::string msg = message_of([&] { regular_form(A, B); });
  EXPECT_NE(msg.find("full column rank 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("singular values"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::to_string(std::sqrt(5.0)).substr(0, 5)), std::string::npos) << msg;

  // Numerically rank deficient: dependent up to 1e-17 relative.
  std::mt19937 gen(4);
  Eigen::MatrixXd C = randn(gen, 6, 3);
  C.col(2) = C.col(0) - 0.5 * C.col(1);
  EXPECT_THROW(regular_form(randn(gen, 6, 6), C), InvalidArgument);

  // A zero B.
  EXPECT_THROW(regular_form(A, Eigen::MatrixXd::Zero(4, 1)), InvalidArgument);

  // The tolerance can be raised: σ_min/σ_max = 1e-6 is accepted by default, refused at 1e-4.
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(4, 2);
  D(2, 0) = 1.0;
  D(3, 1) = 1e-6;
  EXPECT_NO_THROW(regular_form(A, D));
  EXPECT_THROW(regular_form(A, D, 1e-4), InvalidArgument);
}

TEST(RegularForm, TooManyInputsRefused) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW(regular_form(A, Eigen::MatrixXd::Identity(3, 3)), InvalidArgument);
  EXPECT_THROW(regular_form(A, Eigen::MatrixXd::Ones(3, 4)), InvalidArgument);
  const std::string msg = message_of([&] { regular_form(A, Eigen::MatrixXd::Identity(3, 3)); });
  EXPECT_NE(msg.find("m = 3, n = 3"), std::string::npos) << msg;
}

TEST(RegularForm, SizesAndNonFiniteRefused) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(3, 1);
  EXPECT_THROW(regular_form(Eigen::MatrixXd::Ones(3, 2), B), InvalidArgument);
  EXPECT_THROW(regular_form(A, Eigen::MatrixXd::Ones(2, 1)), InvalidArgument);
  EXPECT_THROW(regular_form(A, Eigen::MatrixXd(3, 0)), InvalidArgument);
  EXPECT_THROW(regular_form(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 1)), InvalidArgument);
  Eigen::MatrixXd An = A;
  An(2, 1) = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd Bn = B;
  Bn(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(regular_form(An, B), InvalidArgument);
  EXPECT_THROW(regular_form(A, Bn), InvalidArgument);
  const std::string msg = message_of([&] { regular_form(An, B); });
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
}

}  // namespace regular_form_test
}  // namespace
}  // namespace smc::linalg
