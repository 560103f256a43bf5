// The paper's aircraft case against the independent reference (tests/data/aircraft.json,
// computed with GNU Octave + SLICOT and cross-checked with SciPy).

#include <gtest/gtest.h>

#include <smc/core/design.h>
#include <smc/designers/lqr.h>
#include <smc/linalg/schur.h>
#include <support/json_matrix.h>
#include "support/aircraft_model.h"
#include "support/reference.h"

namespace smc {
namespace {
namespace aircraft_reference_test {

using test::rel_error;
using test::to_matrix;
using test::to_poles;

constexpr double kTol = 1e-8;

class AircraftReference : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() { data_ = new nlohmann::json(test::load_json("aircraft.json")); }
  static void TearDownTestSuite() {
    delete data_;
    data_ = nullptr;
  }

  LinearModel model() const { return test::aircraft_model(*data_); }
  const nlohmann::json& example() const { return (*data_)[GetParam()]; }

  Design run() const {
    const LinearModel m = model();
    DesignOptions options;
    const Eigen::MatrixXd lambda = to_matrix(example()["lambda3_star"]);
    options.tracked_outputs = {"h"};
    return design_controller(m, LqrDesigner(Eigen::MatrixXd::Identity(8, 8)),
                             *make_unit_vector_reaching(lambda.col(0).asDiagonal(), 1.0), options);
  }

  static nlohmann::json* data_;
};

nlohmann::json* AircraftReference::data_ = nullptr;

TEST_P(AircraftReference, SurfaceInvariantsMatchReference) {
  const Design d = run();
  // (G B)⁻¹ G does not depend on Householder signs.
  EXPECT_LT(rel_error(d.G_unit, to_matrix(example()["G_unit"])), kTol);
  EXPECT_LT(rel_error(d.regular_form.B2.cwiseAbs(), to_matrix(example()["B2"]).cwiseAbs()), kTol);
  const Eigen::VectorXcd poles = to_poles(example()["sliding_poles"]);
  ASSERT_EQ(d.surface.sliding_poles.size(), poles.size());
  EXPECT_LT((d.surface.sliding_poles - poles).cwiseAbs().maxCoeff() / poles.cwiseAbs().maxCoeff(),
            kTol);
}

TEST_P(AircraftReference, GainsMatchReference) {
  const Design d = run();
  EXPECT_LT(rel_error(d.L, to_matrix(example()["L"])), kTol);
  EXPECT_LT(rel_error(d.law.matrix("N"), to_matrix(example()["N"])), kTol) << d.law.matrix("N");
  // Rows of M carry the sign of the Householder reflection: compare magnitudes.
  EXPECT_LT(rel_error(d.law.matrix("M").cwiseAbs(), to_matrix(example()["M"]).cwiseAbs()), kTol);
  EXPECT_LT(rel_error(d.law.matrix("P1"), to_matrix(example()["P1"])), kTol);
  ASSERT_TRUE(d.feedforward.has_value());
  EXPECT_LT(rel_error(d.feedforward->F, to_matrix(example()["feedforward_h"])), kTol);
}

TEST_P(AircraftReference, ClosedLoopPolesAreSlidingPolesPlusLambda3Star) {
  const Design d = run();
  const Eigen::VectorXcd ref = to_poles(example()["closed_loop_poles_linear"]);
  const Eigen::VectorXcd ours = d.closed_loop_poles;
  ASSERT_EQ(ours.size(), ref.size());
  // Λ3* may have a repeated eigenvalue; a double pole is computed to about √ε.
  EXPECT_LT((ours - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff(), 1e-6);
}

TEST_P(AircraftReference, ReachingIdentityHolds) {
  const Design d = run();
  const LinearModel m = model();
  // G (A + B L) = Λ3* G, and M = P1 G.
  const Eigen::MatrixXd lhs = d.surface.G * (m.A + m.B * d.L);
  EXPECT_LT(rel_error(lhs, d.Phi * d.surface.G), 1e-10);
  EXPECT_LT(d.identity_residual, 1e-12);
  EXPECT_LT(rel_error(d.law.matrix("M"), d.law.matrix("P1") * d.surface.G), 1e-14);
  // N = −B2⁻¹ M in regular-form sign convention, and G B = B2.
  EXPECT_LT(rel_error(d.surface.G * m.B, d.regular_form.B2), 1e-14);
}

TEST_P(AircraftReference, RiccatiSolutionMatchesReference) {
  const Design d = run();
  // P of the reduced problem is sign-dependent through T; its eigenvalues are not.
  const Eigen::MatrixXd ref = to_matrix(example()["riccati_P"]);
  const Eigen::VectorXd ours_eig = smc::test::ref::symmetric_eigenvalues(d.surface.riccati_P);
  const Eigen::VectorXd ref_eig = smc::test::ref::symmetric_eigenvalues(ref);
  EXPECT_LT(rel_error(ours_eig, ref_eig), kTol);
  double residual = 1.0;
  for (const auto& [name, value] : d.surface.diagnostics) {
    if (name == "riccati_residual") residual = value;
  }
  EXPECT_LT(residual, 1e-14);
}

INSTANTIATE_TEST_SUITE_P(Examples, AircraftReference,
                         ::testing::Values("example1", "example2", "example3_dA", "example3_dB"));

// Loose, documented comparison with the printed appendix (PAPER-NOTES.md, "Where the printed
// appendix disagrees with itself"): the printed gains come from slightly different model data,
// so only signs and orders of magnitude of the dominant entries agree.
TEST(AircraftPaperAppendix, DominantGainsAgreeInSignAndMagnitude) {
  const nlohmann::json data = test::load_json("aircraft.json");
  const LinearModel m = test::aircraft_model(data);
  DesignOptions options;
  options.tracked_outputs = {"h"};
  const Design d = design_controller(
      m, LqrDesigner(Eigen::MatrixXd::Identity(8, 8)),
      *make_unit_vector_reaching(Eigen::Vector2d(-3.0, -3.0).asDiagonal(), 1.0), options);
  const Eigen::MatrixXd printed_L = to_matrix(data["paper_appendix"]["example2"]["L"]);
  const Eigen::MatrixXd printed_F = to_matrix(data["paper_appendix"]["example2"]["F_F"]);
  // The dominant entries of L (alpha and theta columns) agree in sign and within a factor 2.
  for (int row = 0; row < 2; ++row) {
    for (int col : {1, 3}) {
      const double ours = d.L(row, col);
      const double paper = printed_L(row, col);
      EXPECT_GT(ours * paper, 0.0) << "L(" << row << "," << col << ")";
      EXPECT_LT(std::abs(ours / paper), 2.0) << "L(" << row << "," << col << ")";
      EXPECT_GT(std::abs(ours / paper), 0.5) << "L(" << row << "," << col << ")";
    }
  }
  // F_F = −L e_h holds for the printed numbers to three digits, and for ours exactly.
  EXPECT_NEAR(printed_F(0, 0), -printed_L(0, 4), 1e-3);
  EXPECT_NEAR(printed_F(1, 0), -printed_L(1, 4), 1e-3);
  EXPECT_LT(rel_error(d.feedforward->F, -d.L.col(4)), 1e-10);
  // Our elevator-channel F_F has the printed sign and order of magnitude.
  EXPECT_GT(d.feedforward->F(0, 0) * printed_F(0, 0), 0.0);
  EXPECT_LT(std::abs(d.feedforward->F(0, 0) / printed_F(0, 0)), 2.0);
}

}  // namespace aircraft_reference_test
}  // namespace
}  // namespace smc
