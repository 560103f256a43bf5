// Tests of linalg::c2d (ZOH by one exponential of the augmented matrix) against closed forms,
// the identities of the sampled model, and SciPy's cont2discrete(method='zoh') and Octave's
// c2d(ss(A, B, C, D), T, 'zoh') (tests/data/linalg_scipy.json, linalg_octave.json).

#include <gtest/gtest.h>

#include <gmock/gmock.h>
#include <smc/base/error.h>
#include <smc/linalg/c2d.h>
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
namespace c2d_test {

using smc::test::load_json;
using smc::test::message_of;
using smc::test::randn;
using smc::test::rel_error;
using smc::test::to_matrix;
using ::testing::HasSubstr;

constexpr double kEps = std::numeric_limits<double>::epsilon();

TEST(C2d, OfADoubleIntegratorIsTheClosedForm) {
  const Eigen::MatrixXd A = (Eigen::MatrixXd(2, 2) << 0.0, 1.0, 0.0, 0.0).finished();
  const Eigen::MatrixXd B = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
  for (const double T : {1e-3, 0.02, 0.1, 1.0, 10.0}) {
    const SampledModel d = c2d(A, B, T);
    const Eigen::MatrixXd Phi = (Eigen::MatrixXd(2, 2) << 1.0, T, 0.0, 1.0).finished();
    const Eigen::MatrixXd Gamma = (Eigen::MatrixXd(2, 1) << 0.5 * T * T, T).finished();
    EXPECT_LE(rel_error(d.Phi, Phi), 8.0 * kEps) << "T = " << T;
    EXPECT_LE(rel_error(d.Gamma, Gamma), 8.0 * kEps) << "T = " << T;
    EXPECT_NEAR(d.Gamma(0, 0), 0.5 * T * T, 8.0 * kEps * T * T) << "T = " << T;
    EXPECT_EQ(d.T, T);
  }
}

TEST(C2d, OfAFirstOrderLagIsTheClosedForm) {
  // ẋ = −a x + b u: Phi = e^{−aT}, Gamma = b (1 − e^{−aT}) / a = −b expm1(−aT) / a.
  for (const double a : {1e-3, 0.5, 20.0}) {
    for (const double T : {1e-3, 0.01, 0.1, 1.0}) {
      const double b = 3.0;
      const SampledModel d =
          c2d(Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Constant(1, 1, b), T);
      const double phi = std::exp(-a * T);
      const double gamma = -b * std::expm1(-a * T) / a;
      // e^x has relative condition |x| (x = −aT); Gamma is as accurate.
      const double tol = 4.0 * kEps * (2.0 + a * T);
      EXPECT_NEAR(d.Phi(0, 0), phi, tol * phi) << "a = " << a << ", T = " << T;
      EXPECT_NEAR(d.Gamma(0, 0), gamma, 4.0 * tol * gamma) << "a = " << a << ", T = " << T;
    }
  }
}

TEST(C2d, SatisfiesTheIdentitiesOfTheSampledModel) {
  std::mt19937 gen(1978);
  for (int k = 0; k < 12; ++k) {
    const Eigen::Index n = 2 + k % 6;
    const Eigen::Index m = 1 + k % 3;
    const Eigen::MatrixXd A = randn(gen, n, n) / std::sqrt(static_cast<double>(n)) -
                              2.0 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd B = randn(gen, n, m);
    const double T = 0.05 * (1 + k);
    SCOPED_TRACE("n = " + std::to_string(n) + ", T = " + std::to_string(T));
    const SampledModel d = c2d(A, B, T);
    // Gamma = A⁻¹ (Phi − I) B for an invertible A.
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    EXPECT_LE(rel_error(d.Gamma, smc::test::ref::inverse(A) * (d.Phi - I) * B), 1e-12);
    // Two periods of T are one of 2T: Phi(2T) = Phi(T)², Gamma(2T) = (Phi(T) + I) Gamma(T).
    const SampledModel d2 = c2d(A, B, 2.0 * T);
    EXPECT_LE(rel_error(d2.Phi, d.Phi * d.Phi), 1e-13);
    EXPECT_LE(rel_error(d2.Gamma, (d.Phi + I) * d.Gamma), 1e-13);
  }
}

TEST(C2d, MatchesSciPyAndOctave) {
  const nlohmann::json scipy = load_json("linalg_scipy.json");
  const nlohmann::json octave = load_json("linalg_octave.json");
  ASSERT_EQ(scipy.at("c2d").size(), octave.at("c2d").size());
  ASSERT_GE(scipy.at("c2d").size(), 10u);
  for (std::size_t k = 0; k < scipy.at("c2d").size(); ++k) {
    const nlohmann::json& c = scipy.at("c2d")[k];
    const nlohmann::json& o = octave.at("c2d")[k];
    const std::string name = c.at("name");
    ASSERT_EQ(o.at("name").get<std::string>(), name);
    const SampledModel d = c2d(to_matrix(c.at("A")), to_matrix(c.at("B")), c.at("T"));
    EXPECT_LE(rel_error(d.Phi, to_matrix(c.at("Phi"))), 1e-12) << name << " against SciPy";
    EXPECT_LE(rel_error(d.Gamma, to_matrix(c.at("Gamma"))), 1e-12) << name << " against SciPy";
    EXPECT_LE(rel_error(d.Phi, to_matrix(o.at("Phi"))), 1e-12) << name << " against Octave";
    EXPECT_LE(rel_error(d.Gamma, to_matrix(o.at("Gamma"))), 1e-12) << name << " against Octave";
  }
}

TEST(C2d, RefusesBadSizesEntriesAndPeriods) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(2, 1);
  EXPECT_THAT(message_of([&] { c2d(Eigen::MatrixXd::Zero(2, 3), B, 0.1); }),
              HasSubstr("A must be square"));
  EXPECT_THAT(message_of([&] { c2d(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 1), 0.1); }),
              HasSubstr("A must be square and not empty"));
  EXPECT_THAT(message_of([&] { c2d(A, Eigen::MatrixXd::Ones(3, 1), 0.1); }),
              HasSubstr("B must have 2 rows like A, got 3x1"));
  Eigen::MatrixXd bad = B;
  bad(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message_of([&] { c2d(A, bad, 0.1); }), HasSubstr("NaN or infinite"));
  for (const double T : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity()}) {
    EXPECT_THAT(message_of([&] { c2d(A, B, T); }), HasSubstr("T must be finite and > 0"))
        << "T = " << T;
  }
  // e^{1000 T} overflows.
  EXPECT_THAT(message_of([&] { c2d(1000.0 * Eigen::MatrixXd::Identity(2, 2), B, 1.0); }),
              HasSubstr("c2d: expm: e^A overflows"));
  EXPECT_THAT(message_of([&] { c2d(A, B, 1e308); }), HasSubstr("overflow"));
}

}  // namespace c2d_test
}  // namespace
}  // namespace smc::linalg
