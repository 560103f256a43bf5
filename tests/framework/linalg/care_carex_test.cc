// care() on the CAREX benchmark collection (Abels & Benner, SLICOT Working Note 1999-14) against
// SLICOT's SB02OD (GNU Octave's care, tests/data/carex_octave.json, written by
// benchmarks/peers/carex_reference.m), for each method: the SDA (CareMethod::kSda), the Schur
// method (kSchur) and the automatic choice (kAuto).
//
// Reference X: the exact solution where CAREX gives one, else SLICOT's. Bounds:
// - residual (normalized, care.h) ≤ max(1e-13, SLICOT's own);
// - relative error ‖X − X_ref‖_F/‖X_ref‖_F ≤ 10 κ (max(res, nε) + max(res_ref, nε)) for n ≤ 21,
//   with κ = ‖Ω⁻¹‖₂ (‖Q‖ + 2‖A‖‖X‖ + ‖G‖‖X‖²)/‖X‖ the first-order condition number of the CARE
//   (Ω(Z) = A_cᵀ Z + Z A_c, A_c = A − G X_ref, by the SVD of its Kronecker form): a residual r
//   moves X by at most about κ r relative to ‖X‖. Larger cases are only compared to 1e-9;
// - X symmetric, A − G X stable;
// - kAuto: its X is the Schur one whenever it reports kSchur (bit for bit), and it falls back to
//   Schur wherever the SDA loses accuracy (error above 10× Schur's + 1e-12);
// - problems SLICOT rejects: kAuto throws exactly what kSchur throws, or solves them.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/linalg/care.h>
#include <support/json_matrix.h>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include "support/reference.h"

namespace smc::linalg {
namespace {
namespace carex_test {

constexpr double kEps = std::numeric_limits<double>::epsilon();

struct Case {
  std::string label;
  Eigen::MatrixXd A, B, Q, R, X_ref;
  bool slicot_solved = false;
  double ref_residual = 0.0;  // of X_ref: SLICOT's, or ε for an exact X
};

std::vector<Case> load_cases() {
  const nlohmann::json data = smc::test::load_json("carex_octave.json");
  std::vector<Case> out;
  for (const auto& c : data["cases"]) {
    Case k;
    k.label = "CAREX " + c["name"].get<std::string>();
    if (!c["parameter"].is_null()) k.label += " (" + c["parameter"].dump() + ")";
    k.A = smc::test::to_matrix(c["A"]);
    k.B = smc::test::to_matrix(c["B"]);
    k.Q = smc::test::to_matrix(c["Q"]);
    k.R = smc::test::to_matrix(c["R"]);
    k.slicot_solved = c.contains("X");
    if (c.contains("X_exact")) {
      k.X_ref = smc::test::to_matrix(c["X_exact"]);
      k.ref_residual = kEps;
    } else if (k.slicot_solved) {
      k.X_ref = smc::test::to_matrix(c["X"]);
      k.ref_residual = c["residual"].get<double>();
    }
    out.push_back(std::move(k));
  }
  return out;
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all = load_cases();
  return all;
}

Eigen::MatrixXd g_of(const Case& c) {
  return c.B * smc::test::ref::inverse(c.R) * c.B.transpose();
}

// Recomputed from care.h's definition.
double residual_of(const Case& c, const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd G = g_of(c);
  const Eigen::MatrixXd res = c.A.transpose() * X + X * c.A - X * G * X + c.Q;
  return res.norm() / (c.Q.norm() + 2.0 * c.A.norm() * X.norm() + G.norm() * X.squaredNorm());
}

// κ of the header comment.
double condition_of(const Case& c) {
  const Eigen::Index n = c.A.rows();
  const Eigen::MatrixXd G = g_of(c);
  const Eigen::MatrixXd Ac = c.A - G * c.X_ref;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd omega(n * n, n * n);
  // vec(Acᵀ Z + Z Ac) = (I ⊗ Acᵀ + Acᵀ ⊗ I) vec(Z).
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      omega.block(i * n, j * n, n, n) = I(i, j) * Ac.transpose() + Ac(j, i) * I;
    }
  }
  const double sigma_min = smc::test::ref::singular_values(omega).minCoeff();
  const double xn = c.X_ref.norm();
  return (c.Q.norm() + 2.0 * c.A.norm() * xn + G.norm() * xn * xn) / (sigma_min * xn);
}

struct Outcome {
  std::optional<CareSolution> sol;
  std::string error;
};

Outcome run(const Case& c, CareMethod method) {
  CareOptions o;
  o.method = method;
  try {
    return {care(c.A, c.B, c.Q, c.R, o), ""};
  } catch (const CareError& e) {
    return {std::nullopt, e.what()};
  }
}

double rel_error(const Eigen::MatrixXd& X, const Eigen::MatrixXd& ref) {
  return (X - ref).norm() / ref.norm();
}

class Carex : public ::testing::TestWithParam<std::size_t> {};

TEST_P(Carex, EachMethodMatchesSlicotWithinTheConditionOfTheProblem) {
  const Case& c = cases()[GetParam()];
  SCOPED_TRACE(c.label);
  const Eigen::Index n = c.A.rows();
  const double nd = static_cast<double>(n);
  const Outcome schur = run(c, CareMethod::kSchur);
  const Outcome sda = run(c, CareMethod::kSda);
  const Outcome automatic = run(c, CareMethod::kAuto);

  // The fallback is the Schur method itself: the same result, or the same error.
  if (!automatic.sol) {
    EXPECT_EQ(automatic.error, schur.error);
  } else if (automatic.sol->method == CareMethod::kSchur) {
    ASSERT_TRUE(schur.sol.has_value()) << schur.error;
    EXPECT_EQ(automatic.sol->X, schur.sol->X);
  } else {
    ASSERT_TRUE(sda.sol.has_value());
    EXPECT_EQ(automatic.sol->X, sda.sol->X);
    EXPECT_LE(automatic.sol->condition, CareOptions{}.sda_max_condition);
  }
  if (n > 12) {
    ASSERT_TRUE(automatic.sol.has_value());
    EXPECT_EQ(automatic.sol->method, CareMethod::kSchur);
  }
  if (c.X_ref.size() == 0) {
    // No solution to compare with (SLICOT failed and CAREX gives none): our methods either
    // fail the same way or return a stabilizing X with a small residual (checked below).
    EXPECT_FALSE(c.slicot_solved);
  }

  // NaN: no κ (no reference, or n > 21), no error (no solution or no reference).
  const double kNone = std::numeric_limits<double>::quiet_NaN();
  const double kappa = c.X_ref.size() > 0 && n <= 21 ? condition_of(c) : kNone;
  const auto check = [&](const Outcome& out, const char* what) -> double {
    SCOPED_TRACE(what);
    if (!out.sol) return kNone;
    const CareSolution& sol = *out.sol;
    const double res = residual_of(c, sol.X);
    EXPECT_LE(res, std::max(1e-13, c.ref_residual));
    EXPECT_LE((sol.X - sol.X.transpose()).norm(), nd * kEps * sol.X.norm());
    const Eigen::VectorXcd poles = smc::test::ref::eigenvalues(c.A - g_of(c) * sol.X);
    EXPECT_LT(poles.real().maxCoeff(), 0.0);
    if (c.X_ref.size() == 0) return kNone;
    const double err = rel_error(sol.X, c.X_ref);
    if (!std::isnan(kappa)) {
      EXPECT_LE(err,
                10.0 * kappa * (std::max(res, nd * kEps) + std::max(c.ref_residual, nd * kEps)))
          << "κ = " << kappa;
    } else {
      EXPECT_LE(err, 1e-9);
    }
    return err;
  };
  const double err_schur = check(schur, "schur");
  const double err_sda = sda.sol && sda.sol->method == CareMethod::kSda ? check(sda, "sda") : kNone;
  check(automatic, "auto");
  // Wherever the SDA would lose accuracy against the Schur method, kAuto does not use it
  // (false when either error is NaN).
  if (err_sda > 10.0 * err_schur + 1e-12) {
    ASSERT_TRUE(automatic.sol.has_value());
    EXPECT_EQ(automatic.sol->method, CareMethod::kSchur)
        << "SDA error " << err_sda << ", Schur error " << err_schur;
  }
}

INSTANTIATE_TEST_SUITE_P(Slicot, Carex, ::testing::Range<std::size_t>(0, cases().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& info) {
                           std::string name = cases()[info.param].label;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name + "_" + std::to_string(info.param);
                         });

// The ill-conditioned settings where the SDA's inverses lose digits: the measured condition
// estimate sends them to the Schur method.
TEST(CarexFallback, IllConditionedCasesGoToSchur) {
  int checked = 0;
  for (const Case& c : cases()) {
    const bool ill = c.label == "CAREX 2.1 (1e-06)" || c.label == "CAREX 2.2 (1e-08)" ||
                     c.label == "CAREX 2.2 (1e-12)" || c.label == "CAREX 4.1 (12)";
    if (!ill) continue;
    SCOPED_TRACE(c.label);
    ++checked;
    const Outcome automatic = run(c, CareMethod::kAuto);
    ASSERT_TRUE(automatic.sol.has_value()) << automatic.error;
    EXPECT_EQ(automatic.sol->method, CareMethod::kSchur);
    const Outcome sda = run(c, CareMethod::kSda);
    ASSERT_TRUE(sda.sol.has_value());
    ASSERT_EQ(sda.sol->method, CareMethod::kSda);
    EXPECT_GT(sda.sol->condition, CareOptions{}.sda_max_condition);
  }
  EXPECT_EQ(checked, 4);
}

// Well-conditioned small cases are solved by the SDA with the default options.
TEST(CarexFallback, WellConditionedSmallCasesUseSda) {
  int checked = 0;
  for (const Case& c : cases()) {
    const bool fixed = c.label == "CAREX 1.1" || c.label == "CAREX 1.3" || c.label == "CAREX 1.4" ||
                       c.label == "CAREX 1.5";
    if (!fixed) continue;
    SCOPED_TRACE(c.label);
    ++checked;
    const Outcome automatic = run(c, CareMethod::kAuto);
    ASSERT_TRUE(automatic.sol.has_value()) << automatic.error;
    EXPECT_EQ(automatic.sol->method, CareMethod::kSda);
  }
  EXPECT_EQ(checked, 4);
}

}  // namespace carex_test
}  // namespace
}  // namespace smc::linalg
