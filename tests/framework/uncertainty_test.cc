// Tests of smc::match and smc::rho_from_bounds. Matched perturbations are built as B D, unmatched
// parts as projections onto the orthogonal complement of range B (from an independent QR), and
// the ρ formulas of uncertainty.h are evaluated here with 2-norms computed from eigenvalues of
// MᵀM (not from an SVD as the code does).

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/uncertainty.h>
#include <support/expect.h>
#include <support/random.h>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include "support/reference.h"

namespace smc {
namespace {
namespace uncertainty_test {

using smc::test::message_of;
using smc::test::randn;

// ‖M‖₂ = √λmax(MᵀM).
double norm2(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return 0.0;
  const Eigen::MatrixXd G = M.transpose() * M;
  return std::sqrt(std::max(0.0, smc::test::ref::symmetric_eigenvalues(G)(G.rows() - 1)));
}

// Orthogonal projector onto the complement of range B.
Eigen::MatrixXd complement_projector(const Eigen::MatrixXd& B) {
  const Eigen::Index n = B.rows();
  const Eigen::MatrixXd Q = smc::test::ref::orthogonal_factor(B);
  const Eigen::MatrixXd Q1 = Q.leftCols(B.cols());
  return Eigen::MatrixXd::Identity(n, n) - Q1 * Q1.transpose();
}

TEST(Match, MatchedPerturbationRecoversD) {
  std::mt19937 gen(10);
  const int sizes[][3] = {{3, 1, 3}, {5, 2, 5}, {8, 2, 8}, {8, 3, 1}, {20, 6, 4}};
  for (const auto& size : sizes) {
    const int n = size[0], m = size[1], k = size[2];
    SCOPED_TRACE("n=" + std::to_string(n) + " m=" + std::to_string(m) + " k=" + std::to_string(k));
    const Eigen::MatrixXd B = randn(gen, n, m);
    const Eigen::MatrixXd D = randn(gen, m, k);
    const MatchedSplit s = match(B, B * D);
    ASSERT_EQ(s.X.rows(), m);
    ASSERT_EQ(s.X.cols(), k);
    EXPECT_LE((s.X - D).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, D.cwiseAbs().maxCoeff()));
    EXPECT_TRUE(s.matched);
    EXPECT_LE(s.unmatched_norm, 1e-12 * norm2(B * D));
    EXPECT_LE(s.relative_unmatched, 1e-12);
    EXPECT_NEAR(s.norm, norm2(D), 1e-12 * norm2(D));
  }
}

TEST(Match, UnmatchedPartIsTheComponentOrthogonalToRangeB) {
  std::mt19937 gen(11);
  for (int trial = 0; trial < 5; ++trial) {
    const int n = 4 + trial, m = 1 + trial % 3, k = 2 + trial;
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Eigen::MatrixXd B = randn(gen, n, m);
    const Eigen::MatrixXd D = randn(gen, m, k);
    const Eigen::MatrixXd W = complement_projector(B) * randn(gen, n, k);  // ⟂ range B
    ASSERT_LE((B.transpose() * W).norm(), 1e-12 * B.norm() * W.norm());
    const Eigen::MatrixXd Delta = B * D + W;
    const MatchedSplit s = match(B, Delta);
    EXPECT_FALSE(s.matched);
    EXPECT_NEAR(s.unmatched_norm, norm2(W), 1e-12 * norm2(Delta));
    EXPECT_NEAR(s.relative_unmatched, norm2(W) / norm2(Delta), 1e-12);
    // The matched part is still D: B⁺ W = 0.
    EXPECT_LE((s.X - D).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, D.cwiseAbs().maxCoeff()));
    EXPECT_NEAR(s.norm, norm2(D), 1e-12 * norm2(D));
  }
}

TEST(Match, PurelyUnmatchedAndZero) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(3, 1);
  B(2, 0) = 2.0;
  Eigen::MatrixXd Delta = Eigen::MatrixXd::Zero(3, 2);
  Delta(0, 0) = 3.0;
  Delta(1, 1) = -4.0;  // rows 0 and 1: entirely outside range B = span(e3)
  const MatchedSplit s = match(B, Delta);
  EXPECT_FALSE(s.matched);
  EXPECT_NEAR(s.unmatched_norm, 4.0, 1e-15);
  EXPECT_NEAR(s.relative_unmatched, 1.0, 1e-15);
  EXPECT_NEAR(s.norm, 0.0, 1e-15);

  const MatchedSplit z = match(B, Eigen::MatrixXd::Zero(3, 2));
  EXPECT_TRUE(z.matched);
  EXPECT_EQ(z.relative_unmatched, 0.0);
  EXPECT_EQ(z.norm, 0.0);
}

TEST(Match, NearlyMatchedBoundary) {
  // relative_unmatched ≤ 1e-9 counts as matched.
  std::mt19937 gen(12);
  const Eigen::MatrixXd B = randn(gen, 5, 2);
  const Eigen::MatrixXd BD = B * randn(gen, 2, 5);
  Eigen::MatrixXd W = complement_projector(B) * randn(gen, 5, 5);
  W *= norm2(BD) / norm2(W);
  EXPECT_TRUE(match(B, BD + 1e-11 * W).matched);
  EXPECT_FALSE(match(B, BD + 1e-7 * W).matched);
}

TEST(Match, SizesAndNonFinite) {
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(3, 1);
  EXPECT_THROW(match(B, Eigen::MatrixXd::Ones(2, 3)), InvalidArgument);
  Eigen::MatrixXd Dn = Eigen::MatrixXd::Ones(3, 3);
  Dn(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(match(B, Dn), InvalidArgument);
  Eigen::MatrixXd Bn = B;
  Bn(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(match(Bn, Eigen::MatrixXd::Ones(3, 3)), InvalidArgument);
  const std::string msg = message_of([&] { match(B, Eigen::MatrixXd::Ones(2, 3)); });
  EXPECT_NE(msg.find("3 rows"), std::string::npos) << msg;
}

struct Scenario {
  Eigen::MatrixXd B, L, D, E, F;
  UncertaintyBounds bounds;
};

Scenario matched_scenario(std::mt19937& gen, int n, int m, int l, double e_norm) {
  Scenario s;
  s.B = randn(gen, n, m);
  s.L = randn(gen, m, n);
  s.D = randn(gen, m, n);
  s.E = randn(gen, m, m);
  s.E *= e_norm / norm2(s.E);
  s.F = randn(gen, m, l);
  s.bounds.delta_A = s.B * s.D;
  s.bounds.delta_B = s.B * s.E;
  s.bounds.C = s.B * s.F;
  s.bounds.v_max = 0.7;
  s.bounds.w_max = 0.05;
  return s;
}

TEST(RhoFromBounds, MatchesTheDocumentedFormulas) {
  std::mt19937 gen(20);
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const int n = 3 + trial, m = 1 + trial % 3, l = 1 + trial % 2;
    const Scenario s = matched_scenario(gen, n, m, l, 0.1 + 0.15 * trial);
    const RhoBound r = rho_from_bounds(s.B, s.L, s.bounds);
    EXPECT_TRUE(r.matched);
    EXPECT_TRUE(r.notes.empty());
    const double nD = norm2(s.D), nE = norm2(s.E), nF = norm2(s.F), nL = norm2(s.L);
    const double nEL = norm2(s.E * s.L);
    const double gain = 1.0 / (1.0 - nE);
    const double w = s.bounds.w_max, v = s.bounds.v_max;
    const double tol = 1e-10;
    EXPECT_NEAR(r.alpha, gain * ((2 * nD + nL + nEL) * w + nF * v), tol * r.alpha);
    EXPECT_NEAR(r.beta, gain * (nD + nL), tol * r.beta);
    EXPECT_NEAR(r.alpha_tight, gain * ((nD + nL) * w + nF * v), tol * r.alpha_tight);
    EXPECT_NEAR(r.beta_tight, gain * (nD + nEL), tol * r.beta_tight);
    // The re-derived bound is never larger than the printed one.
    EXPECT_LE(r.alpha_tight, r.alpha);
    EXPECT_LE(r.beta_tight, r.beta);
    // The splits are those of match().
    EXPECT_LE((r.D.X - s.D).norm(), 1e-10 * s.D.norm());
    EXPECT_LE((r.E.X - s.E).norm(), 1e-10 * s.E.norm());
    EXPECT_LE((r.F.X - s.F).norm(), 1e-10 * s.F.norm());
  }
}

TEST(RhoFromBounds, AbsentPerturbationsCountAsZero) {
  std::mt19937 gen(21);
  const Eigen::MatrixXd B = randn(gen, 4, 2);
  const Eigen::MatrixXd L = randn(gen, 2, 4);
  UncertaintyBounds bounds;
  bounds.w_max = 0.3;
  bounds.v_max = 5.0;  // no C: no disturbance term
  const RhoBound r = rho_from_bounds(B, L, bounds);
  const double nL = norm2(L);
  EXPECT_NEAR(r.alpha, nL * 0.3, 1e-12 * nL);
  EXPECT_NEAR(r.beta, nL, 1e-12 * nL);
  EXPECT_NEAR(r.alpha_tight, nL * 0.3, 1e-12 * nL);
  EXPECT_EQ(r.beta_tight, 0.0);
  EXPECT_TRUE(r.matched);

  // Only ΔB: β_tight = ‖EL‖ / (1 − ‖E‖) ≤ β = ‖L‖ / (1 − ‖E‖).
  const Eigen::MatrixXd E = 0.4 * Eigen::MatrixXd::Identity(2, 2);
  bounds.delta_B = B * E;
  const RhoBound rb = rho_from_bounds(B, L, bounds);
  EXPECT_NEAR(rb.beta_tight, 0.4 * nL / 0.6, 1e-12 * nL);
  EXPECT_NEAR(rb.beta, nL / 0.6, 1e-12 * nL);
  EXPECT_NEAR(rb.alpha, (nL + 0.4 * nL) * 0.3 / 0.6, 1e-12 * nL);
}

TEST(RhoFromBounds, UnmatchedPerturbationIsReported) {
  std::mt19937 gen(22);
  Scenario s = matched_scenario(gen, 5, 2, 1, 0.2);
  const Eigen::MatrixXd W = complement_projector(s.B) * randn(gen, 5, 5);
  s.bounds.delta_A = s.B * s.D + W;
  const RhoBound r = rho_from_bounds(s.B, s.L, s.bounds);
  EXPECT_FALSE(r.matched);
  EXPECT_FALSE(r.D.matched);
  EXPECT_TRUE(r.E.matched);
  EXPECT_NEAR(r.D.unmatched_norm, norm2(W), 1e-12 * norm2(W));
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("delta_A"), std::string::npos) << r.notes[0];
  EXPECT_NE(r.notes[0].find("not matched"), std::string::npos) << r.notes[0];
  // The bound covers the matched part D only.
  const double nD = norm2(s.D), nE = norm2(s.E), nL = norm2(s.L);
  EXPECT_NEAR(r.beta, (nD + nL) / (1 - nE), 1e-10 * r.beta);
}

TEST(RhoFromBounds, InputUncertaintyTooLargeThrows) {
  std::mt19937 gen(23);
  for (const double e_norm : {1.0 + 1e-9, 1.5, 10.0}) {
    const Scenario s = matched_scenario(gen, 4, 2, 1, e_norm);
    EXPECT_THROW(rho_from_bounds(s.B, s.L, s.bounds), DesignError) << e_norm;
    const std::string msg = message_of([&] { rho_from_bounds(s.B, s.L, s.bounds); });
    EXPECT_NE(msg.find(">= 1"), std::string::npos) << msg;
  }
  // Just below 1 is accepted, with a large gain 1/(1 − ‖E‖).
  const Scenario ok = matched_scenario(gen, 4, 2, 1, 0.99);
  const RhoBound r = rho_from_bounds(ok.B, ok.L, ok.bounds);
  EXPECT_NEAR(r.beta, (norm2(ok.D) + norm2(ok.L)) / 0.01, 1e-6 * r.beta);
}

TEST(RhoFromBounds, BadBoundsAndSizes) {
  std::mt19937 gen(24);
  const Scenario s = matched_scenario(gen, 4, 2, 1, 0.2);
  for (const double bad : {-1.0, -1e-300, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    UncertaintyBounds w = s.bounds;
    w.w_max = bad;
    EXPECT_THROW(rho_from_bounds(s.B, s.L, w), InvalidArgument) << bad;
    UncertaintyBounds v = s.bounds;
    v.v_max = bad;
    EXPECT_THROW(rho_from_bounds(s.B, s.L, v), InvalidArgument) << bad;
  }
  UncertaintyBounds neg = s.bounds;
  neg.w_max = -0.5;
  const std::string msg = message_of([&] { rho_from_bounds(s.B, s.L, neg); });
  EXPECT_NE(msg.find("w_max"), std::string::npos) << msg;

  EXPECT_THROW(rho_from_bounds(s.B, Eigen::MatrixXd::Ones(2, 3), s.bounds), InvalidArgument);
  UncertaintyBounds wrong_a = s.bounds;
  wrong_a.delta_A = Eigen::MatrixXd::Ones(4, 3);
  EXPECT_THROW(rho_from_bounds(s.B, s.L, wrong_a), InvalidArgument);
  const std::string amsg = message_of([&] { rho_from_bounds(s.B, s.L, wrong_a); });
  EXPECT_NE(amsg.find("uncertainty.delta_A: must be 4x4"), std::string::npos) << amsg;
  UncertaintyBounds wrong_b = s.bounds;
  wrong_b.delta_B = Eigen::MatrixXd::Ones(4, 3);
  EXPECT_THROW(rho_from_bounds(s.B, s.L, wrong_b), InvalidArgument);
  UncertaintyBounds wrong_rows = s.bounds;
  wrong_rows.C = Eigen::MatrixXd::Ones(3, 1);
  EXPECT_THROW(rho_from_bounds(s.B, s.L, wrong_rows), InvalidArgument);
}

}  // namespace uncertainty_test
}  // namespace
}  // namespace smc
