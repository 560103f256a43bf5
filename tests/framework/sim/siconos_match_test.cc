// smc's implicit constant_rate law on the sampled model against Siconos 4.4's LinearSMCimproved
// (tests/siconos/siconos_reference.json, written by tests/siconos/siconos_reference.py with
// Debian's python3-siconos; the equations are in tests/siconos/README.md).
//
// LinearSMCimproved at sample k, with s = C x, (Φ, Γ) the ZOH model at the period h:
//   ueq = (CΓ)⁻¹ C (I − Φ) x,   λ ∈ −α Sgn(CΓ λ + s),   u = ueq + λ (+ up).
// With one input and CΓ > 0, λ = clip(−s / CΓ, −α, α), so the s it places at the next sample,
// C (Φ x + Γ u) = s + CΓ λ, is the soft threshold of s at α CΓ, and u = (CΓ)⁻¹ (that − CΦ x).
// That is smc's implicit constant_rate step with G = C and T k = α CΓ, i.e. k = α CΓ / h: the
// same law, computed in another order. Siconos' plant is the exact ZOH loop
// x ← Φ x + Γ u + Γ_b b (b = B d, a constant matched disturbance), which the test flies with
// smc's c2d: the trajectories differ only by Siconos' LSODAR-integrated Φ, Γ against smc's
// exponential, and rounding.

#include <gtest/gtest.h>

#include <smc/core/reaching_law.h>
#include <smc/core/sampled_controller.h>
#include <smc/core/smoothing.h>
#include <smc/linalg/c2d.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/json_matrix.h"
#include "support/reference.h"

namespace smc {
namespace {
namespace siconos_match_test {

using test::to_matrix;

// x, u, s per sample: to 1e-8 relative to max(1, |value|).
constexpr double kTol = 1e-8;
// s = 0 "exactly" once sliding.
constexpr double kZero = 1e-12;

const nlohmann::json& reference() {
  static const nlohmann::json doc = [] {
    std::ifstream in(SMC_SICONOS_REFERENCE);
    if (!in) throw std::runtime_error("cannot open " + std::string(SMC_SICONOS_REFERENCE));
    return nlohmann::json::parse(in);
  }();
  return doc;
}

// The cases siconos_reference.py writes (its REFERENCE_CASES), without and with Siconos'
// perturbation prediction.
const std::vector<std::string> kLawCases = {
    "SMCTest_LinearSMCimproved",
    "P3_LinearSMCimproved_h0.01",
    "P3_LinearSMCimproved_h0.001",
    "P3_LinearSMCimproved_h0.01_dist",
};
const std::vector<std::string> kPredictionCases = {
    "P3_LinearSMCimproved_h0.01_dist_pred0",
    "P3_LinearSMCimproved_h0.01_dist_pred1",
    "P3_LinearSMCimproved_h0.001_dist_pred0",
};

const nlohmann::json& case_named(const std::string& name) {
  for (const nlohmann::json& c : reference()["cases"]) {
    if (c["name"] == name) return c;
  }
  throw std::runtime_error("no case " + name + " in " + std::string(SMC_SICONOS_REFERENCE));
}

// |a − b| / max(1, |b|), the largest over the entries.
double rel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double e = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    e = std::max(e, std::abs(a(i) - b(i)) / std::max(1.0, std::abs(b(i))));
  }
  return e;
}

// Siconos' rows at the stored samples k, and smc's at every sample it flew.
struct Flight {
  std::string name;
  Eigen::MatrixXd A, B, C;
  double h = 0.0, alpha = 0.0, CG = 0.0;
  Eigen::VectorXd d;     // The matched disturbance (zeros without one).
  bool predict = false;  // Siconos predicts the perturbation.
  int samples = 0, k_reach = 0;
  linalg::SampledModel model;
  std::vector<int> k;                       // The stored samples.
  std::vector<Eigen::VectorXd> x, u, s;     // Siconos at k[i].
  std::vector<Eigen::VectorXd> ox, ou, os;  // smc at every sample.
  int our_reach = -1;  // smc's first sample with |s| <= T k (its step places s = 0).
};

// Siconos' run `name`, and smc's law flown on the same loop for `samples` samples (Siconos'
// number when 0), predicting the disturbance when `predict`.
Flight fly(const std::string& name, bool predict, int samples = 0) {
  const nlohmann::json& c = case_named(name);
  Flight r;
  r.name = name;
  r.A = to_matrix(c["A"]);
  r.B = to_matrix(c["B"]);
  r.C = to_matrix(c["C"]);
  r.h = c["h"];
  r.alpha = c["alpha"];
  r.samples = c["samples"];
  r.k_reach = c["k_reach"];
  r.predict = !c["prediction"].is_null();
  const Eigen::Index n = r.A.rows(), m = r.B.cols();
  r.d = c["d"].is_null() ? Eigen::VectorXd::Zero(m) : Eigen::VectorXd(to_matrix(c["d"]));
  for (std::size_t i = 0; i < c["k"].size(); ++i) {
    r.k.push_back(c["k"][i]);
    r.x.push_back(to_matrix(c["x"][i]));
    r.u.push_back(to_matrix(c["u"][i]));
    r.s.push_back(to_matrix(c["s"][i]));
  }

  r.model = linalg::c2d(r.A, r.B, r.h);
  // One sliding variable per input; the relay is the soft threshold only with C Γ > 0 (for
  // several inputs it would also need a diagonal C Γ).
  EXPECT_EQ(m, 1);
  EXPECT_EQ(r.C.rows(), 1);
  r.CG = (r.C * r.model.Gamma)(0, 0);
  EXPECT_GT(r.CG, 0.0) << "Siconos' relay is the soft threshold only for C Gamma > 0";
  const double k = r.alpha * r.CG / r.h;

  SlidingModeGains g;
  g.G = r.C;
  g.W = test::ref::inverse(Eigen::MatrixXd(r.C * r.B));
  g.L = Eigen::MatrixXd::Zero(m, n);
  g.F = Eigen::MatrixXd::Zero(m, 0);
  g.X_ss = Eigen::MatrixXd::Zero(n, 0);
  SampledLawOptions options;
  options.predict_disturbance = predict;
  const std::unique_ptr<Controller> controller = make_sampled_controller(
      g, r.model, make_constant_rate_reaching(Eigen::VectorXd::Constant(m, k)), make_no_smoothing(),
      Discretization::kImplicit, options);

  // Siconos' plant: x ← Φ x + Γ u + Γ_b b, Γ_b = ∫₀ʰ e^{At} dt, b = B d.
  const Eigen::MatrixXd Gb = linalg::c2d(r.A, Eigen::MatrixXd::Identity(n, n), r.h).Gamma;
  const Eigen::VectorXd bd = Gb * (r.B * r.d);
  Eigen::VectorXd x = to_matrix(c["x0"]), u(m), s(m);
  const Eigen::VectorXd command(0);
  controller->reset();
  for (int j = 0; j < (samples > 0 ? samples : r.samples); ++j) {
    controller->sample(x, command, r.h, u, s);
    if (r.our_reach < 0 && std::abs(s(0)) <= r.h * k) r.our_reach = j;
    r.ox.push_back(x);
    r.ou.push_back(u);
    r.os.push_back(s);
    x = (r.model.Phi * x + r.model.Gamma * u + bd).eval();
  }
  return r;
}

class SiconosLaw : public ::testing::TestWithParam<std::string> {};
class SiconosPrediction : public ::testing::TestWithParam<std::string> {};

// The file holds the cases of the test, each with what the test reads.
TEST(SiconosReference, HoldsTheCasesOfTheTest) {
  std::vector<std::string> names, expected = kLawCases;
  expected.insert(expected.end(), kPredictionCases.begin(), kPredictionCases.end());
  for (const nlohmann::json& c : reference()["cases"]) names.push_back(c["name"]);
  EXPECT_EQ(names, expected);
  for (const nlohmann::json& c : reference()["cases"]) {
    SCOPED_TRACE(c["name"].get<std::string>());
    EXPECT_EQ(c["controller"], "LinearSMCimproved");
    const bool predicts = std::find(kPredictionCases.begin(), kPredictionCases.end(),
                                    c["name"].get<std::string>()) != kPredictionCases.end();
    EXPECT_EQ(!c["prediction"].is_null(), predicts);
    const std::size_t rows = c["k"].size();
    EXPECT_EQ(c["x"].size(), rows);
    EXPECT_EQ(c["u"].size(), rows);
    EXPECT_EQ(c["s"].size(), rows);
    EXPECT_EQ(c["k"][0], 0);
    EXPECT_EQ(c["k"][rows - 1], c["samples"].get<int>() - 1);
    // The reaching window is stored in full.
    const int kr = c["k_reach"];
    for (int j = kr - 5; j <= kr + 10; ++j) {
      EXPECT_NE(std::find(c["k"].begin(), c["k"].end(), j), c["k"].end()) << "sample " << j;
    }
  }
}

// The largest errors of smc's flight against Siconos' rows: x, s, u away from the reaching
// sample, and at it u, u once −δs / CΓ is taken out, and the bound of u that δs justifies
// (see below), all relative to max(1, |u|).
struct Errors {
  double x = 0.0, u = 0.0, s = 0.0, u_reach = 0.0, u_reach_corrected = 0.0, u_reach_bound = 0.0;
};

// u at the reaching sample once −δs / CΓ is taken out.
constexpr double kReachCorrected = 1e-10;

// Over the stored samples up to `last`, u shifted by `du_reach` at the reaching sample.
Errors compare(const Flight& r, int last, double du_reach = 0.0) {
  Errors e;
  for (std::size_t i = 0; i < r.k.size() && r.k[i] <= last; ++i) {
    const int j = r.k[i];
    e.x = std::max(e.x, rel(r.ox[j], r.x[i]));
    e.s = std::max(e.s, rel(r.os[j], r.s[i]));
    if (j != r.k_reach) {
      e.u = std::max(e.u, rel(r.ou[j], r.u[i]));
      continue;
    }
    const double u = r.ou[j](0) + du_reach, scale = std::max(1.0, std::abs(r.u[i](0)));
    e.u_reach = std::abs(u - r.u[i](0)) / scale;
    const double ds = r.os[j](0) - r.s[i](0);
    e.u_reach_corrected = std::abs(u - r.u[i](0) + ds / r.CG) / scale;
    e.u_reach_bound = kTol + std::abs(ds) / r.CG / scale;
  }
  return e;
}

// Without the prediction the laws are the same: x, u, s agree at every stored sample to 1e-8,
// and both reach in the same sample (Siconos: the first ‖λ‖∞ < α; smc: the first |s| ≤ T k).
// The reaching sample's u is the least accurate: there λ = −s / CΓ is inside its bound, so
// u = −(CΓ)⁻¹ C Φ x reads the gap δs of the two loops' s (Siconos' LSODAR-integrated Φ, Γ
// against smc's exponential, grown over the reaching phase) magnified by 1 / CΓ ≈ 1 / h:
// δu = −(δs + C (Φ − I) δx) / CΓ. So that sample's u is held to 1e-8 + |δs| / CΓ (measured:
// within 1e-8 all the same, 5e-9 at h = 1e-3), and to 1e-10 once −δs / CΓ is taken out (4e-12
// measured), which checks the analysis. smc's default, the prediction on, flies the same where
// there is no disturbance (its ŵ is rounding).
TEST_P(SiconosLaw, ImplicitConstantRateIsLinearSMCimproved) {
  const Flight r = fly(GetParam(), false);
  ASSERT_FALSE(r.predict);
  EXPECT_EQ(r.our_reach, r.k_reach) << "the sample the relay leaves its bound";
  const Errors e = compare(r, r.samples);
  EXPECT_LE(e.x, kTol);
  EXPECT_LE(e.s, kTol);
  EXPECT_LE(e.u, kTol);
  EXPECT_LE(e.u_reach, e.u_reach_bound);
  EXPECT_LE(e.u_reach_corrected, kReachCorrected);
  std::printf(
      "[ siconos  ] %-40s rows %4zu/%4d k_r %4d  max rel err x %.2e  u %.2e  s %.2e"
      "  u at k_r %.2e (%.2e without -ds/CG)\n",
      r.name.c_str(), r.k.size(), r.samples, r.k_reach, e.x, e.u, e.s, e.u_reach,
      e.u_reach_corrected);
  if (r.d.isZero(0.0)) {
    const Flight p = fly(GetParam(), true);
    const Errors ep = compare(p, p.samples);
    EXPECT_LE(std::max({ep.x, ep.s, ep.u}), kTol) << "with the prediction on";
    EXPECT_LE(ep.u_reach, ep.u_reach_bound) << "with the prediction on";
    std::printf("[ siconos  ] %-40s smc predicting: x %.2e  u %.2e  s %.2e  u at k_r %.2e\n", "",
                ep.x, ep.u, ep.s, ep.u_reach);
  }
}

// With the prediction the two differ from the reaching sample k_r on, by design on both sides.
// smc's ŵ = (CΓ)⁻¹ (s − C (Φ x⁻ + Γ u⁻)) is the prediction error of the whole last step,
// the disturbance exactly from the second sample on, and is used as soon as |s| ≤ T k
// (|λ| ≤ α) after a sample within the limits: from k_r. Siconos' C p_k = s_k + C p̃_{k−1}
// assumes the last sample placed s = −C p̃ (λ inside its bound), so its first sample with
// ‖λ‖∞ < α only marks the sliding phase (up = 0) and it cancels from k_r + 1 (order 0:
// C p̃ = C p_k; order 1: 2 C p_k − C p_{k−1}, the same for a constant d). So:
//   k < k_r:  the prediction is off in both: x, u, s agree to 1e-8, as without it;
//   k = k_r:  x and s agree, and u_smc = u_Siconos − d (u as above, δs / CΓ taken out);
//   k_r + 1:  s_smc = 0 where Siconos has s = C Γ_b B d = C Γ d (one more sample of d);
//   k > k_r:  both apply u = −(CΓ)⁻¹ C Φ x − d (the invariant, checked on each side), so
//             x_smc − x_Siconos = Π^{k − k_r − 1} (−Γ d), Π = (I − Γ (CΓ)⁻¹ C) Φ, the sliding
//             loop acting on that one sample of d, and u differs by −(CΓ)⁻¹ C Φ of it: both
//             compared to 1e-8 once the propagated lag is taken out;
//   s = 0 to 1e-12 from k_r + 1 (smc) and k_r + 2 (Siconos) to the end, and smc flown 10 times
//   longer keeps it there with u → −d.
TEST_P(SiconosPrediction, CancelsTheDisturbanceOneSampleBeforeSiconos) {
  const std::string name = GetParam();
  const Flight r = fly(name, true, 10 * case_named(name)["samples"].get<int>());
  ASSERT_TRUE(r.predict);
  EXPECT_EQ(r.our_reach, r.k_reach) << "the sample the relay leaves its bound";
  const Eigen::Index n = r.A.rows();
  const double d = r.d(0);
  const Eigen::MatrixXd Pi =
      (Eigen::MatrixXd::Identity(n, n) - r.model.Gamma * r.C / r.CG) * r.model.Phi;
  const Eigen::RowVectorXd ueq = -(r.C * r.model.Phi) / r.CG;  // u + d while sliding
  const Errors e = compare(r, r.k_reach, d);
  Eigen::VectorXd lag = -r.model.Gamma * r.d;  // x_smc − x_Siconos at k_r + 1
  int lag_at = r.k_reach + 1;
  double elag_x = 0.0, elag_u = 0.0, einv = 0.0, s_smc = 0.0, s_sic = 0.0;
  for (std::size_t i = 0; i < r.k.size(); ++i) {
    const int j = r.k[i];
    if (j <= r.k_reach) continue;
    for (; lag_at < j; ++lag_at) lag = (Pi * lag).eval();
    elag_x = std::max(elag_x, rel(r.ox[j] - lag, r.x[i]));
    elag_u = std::max(elag_u, rel(r.ou[j] - ueq * lag, r.u[i]));
    if (j == r.k_reach + 1) {
      EXPECT_LE(rel(r.s[i], r.C * r.model.Gamma * r.d), kTol)
          << "Siconos: one more sample of the disturbance, s = C Gamma d";
    } else {
      s_sic = std::max(s_sic, std::abs(r.s[i](0)));
    }
    einv = std::max(
        einv, std::abs(r.u[i](0) - (ueq * r.x[i])(0) + d) / std::max(1.0, std::abs(r.u[i](0))));
  }
  for (int j = r.k_reach; j < static_cast<int>(r.ox.size()); ++j) {
    if (j > r.k_reach) s_smc = std::max(s_smc, std::abs(r.os[j](0)));
    einv = std::max(
        einv, std::abs(r.ou[j](0) - (ueq * r.ox[j])(0) + d) / std::max(1.0, std::abs(r.ou[j](0))));
  }
  const double u_end = r.ou.back()(0);
  EXPECT_LE(e.x, kTol);
  EXPECT_LE(e.s, kTol);
  EXPECT_LE(e.u, kTol);
  EXPECT_LE(e.u_reach, e.u_reach_bound);
  EXPECT_LE(e.u_reach_corrected, kReachCorrected);
  EXPECT_LE(elag_x, kTol);
  EXPECT_LE(elag_u, kTol);
  EXPECT_LE(einv, kTol);
  EXPECT_LE(s_smc, kZero);
  EXPECT_LE(s_sic, kZero);
  EXPECT_NEAR(u_end, -d, 1e-9) << "u -> -d as x -> 0 on the surface";
  std::printf(
      "[ siconos  ] %-40s rows %4zu/%4d k_r %4d  to k_r: max rel err x %.2e  u %.2e"
      "  s %.2e  u+d at k_r %.2e (%.2e without -ds/CG);  after, the lag taken out:"
      " x %.2e  u %.2e;  u = ueq(x) - d to %.2e;  |s| after: smc %.1e Siconos %.1e;"
      "  smc u + d at %g s: %.1e\n",
      r.name.c_str(), r.k.size(), r.samples, r.k_reach, e.x, e.u, e.s, e.u_reach,
      e.u_reach_corrected, elag_x, elag_u, einv, s_smc, s_sic,
      static_cast<double>(r.ox.size()) * r.h, u_end + d);
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = info.param;
  std::replace(s.begin(), s.end(), '.', '_');
  return s;
}

INSTANTIATE_TEST_SUITE_P(Siconos, SiconosLaw, ::testing::ValuesIn(kLawCases), test_name);
INSTANTIATE_TEST_SUITE_P(Siconos, SiconosPrediction, ::testing::ValuesIn(kPredictionCases),
                         test_name);

}  // namespace siconos_match_test
}  // namespace
}  // namespace smc
