// Tests of LqrDesigner by optimality properties rather than by re-running its own formulas:
// the sliding poles are stable, the Riccati residual is small, P is the cost matrix of K, any
// other gain costs more (with a vanishing first-order variation at K), a scalar multiple of Q
// gives the same surface, and bad weights are refused.
//
// With q2 = −K q1 and T Q Tᵀ = [Q11 Q12; Q21 Q22], the cost ∫ xᵀQx dt = q1(0)ᵀ P_K q1(0) with
//   Λ1ᵀ P_K + P_K Λ1 + Q_K = 0,  Λ1 = A11 − A12 K,  Q_K = Q11 − Q12 K − KᵀQ21 + KᵀQ22 K,
// so trace(P_K) is the expected cost over isotropic initial states.
//
// Tolerance: the "riccati_residual" diagnostic comes from linalg::care with default options,
// whose Newton refinement stops below CareOptions::residual_tolerance = 1e-13; the bound checked
// is max(1e-13, kC · n · ε) with kC = 1 (see care_test.cc; worst observed here is reported as a
// test property).

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/design.h>
#include <smc/core/reaching_law.h>
#include <smc/designers/lqr.h>
#include <smc/linalg/lyap.h>
#include <smc/linalg/regular_form.h>
#include <support/aircraft_model.h>
#include <support/expect.h>
#include <support/json_matrix.h>
#include <support/poles.h>
#include <support/random.h>
#include <algorithm>
#include <complex>
#include <limits>
#include <random>
#include <string>
#include <vector>
#include "support/reference.h"

namespace smc {
namespace {
namespace lqr_designer_test {

using smc::test::message_of;
using smc::test::randn;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kC = 1.0;
constexpr double kNewtonStop = 1e-13;

double diagnostic(const Surface& s, const std::string& name) {
  for (const auto& [key, value] : s.diagnostics) {
    if (key == name) return value;
  }
  ADD_FAILURE() << "no diagnostic " << name;
  return std::numeric_limits<double>::quiet_NaN();
}

double max_real(const Eigen::MatrixXd& M) {
  return smc::test::ref::eigenvalues(M).real().maxCoeff();
}

double min_eig(const Eigen::MatrixXd& S) {
  return smc::test::ref::symmetric_eigenvalues(0.5 * (S + S.transpose())).minCoeff();
}

// Weights of the reduced problem in regular-form coordinates.
struct Weights {
  Eigen::MatrixXd Q11, Q12, Q21, Q22;
};

Weights partition(const linalg::RegularForm& rf, const Eigen::MatrixXd& Q) {
  const Eigen::Index r = rf.n() - rf.m(), m = rf.m();
  const Eigen::MatrixXd Qt = rf.T * Q * rf.T.transpose();
  return {Qt.topLeftCorner(r, r), Qt.topRightCorner(r, m), Qt.bottomLeftCorner(m, r),
          Qt.bottomRightCorner(m, m)};
}

// Cost matrix P_K of the surface gain K (requires A11 − A12 K Hurwitz).
Eigen::MatrixXd cost_matrix(const linalg::RegularForm& rf, const Weights& w,
                            const Eigen::MatrixXd& K) {
  const Eigen::MatrixXd Lambda1 = rf.A11 - rf.A12 * K;
  Eigen::MatrixXd QK = w.Q11 - w.Q12 * K - K.transpose() * w.Q21 + K.transpose() * w.Q22 * K;
  QK = 0.5 * (QK + QK.transpose()).eval();
  return linalg::lyap(Lambda1.transpose(), QK);
}

double multiset_distance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  std::vector<std::complex<double>> rest(b.data(), b.data() + b.size());
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    auto best = std::min_element(rest.begin(), rest.end(), [&](const auto& p, const auto& q) {
      return std::abs(p - a(i)) < std::abs(q - a(i));
    });
    worst = std::max(worst, std::abs(*best - a(i)));
    rest.erase(best);
  }
  return worst;
}

// Checks a design of (A, B) with weight Q; returns riccati_residual / (r ε), r = n − m.
double check_design(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                    std::mt19937& gen) {
  const linalg::RegularForm rf = linalg::regular_form(A, B);
  const Eigen::Index n = rf.n(), m = rf.m(), r = n - m;
  const double rd = static_cast<double>(r);
  const LqrDesigner designer(Q);
  EXPECT_EQ(designer.name(), "lqr");
  const Surface s = designer.design(rf);
  EXPECT_EQ(s.designer, "lqr");
  if (s.K.rows() != m || s.K.cols() != r || s.riccati_P.rows() != r || s.riccati_P.cols() != r) {
    ADD_FAILURE() << "K is " << s.K.rows() << "x" << s.K.cols() << ", P is " << s.riccati_P.rows()
                  << "x" << s.riccati_P.cols();
    return std::numeric_limits<double>::infinity();
  }

  // Surface record: G = [K I] T, so G B = B2.
  Eigen::MatrixXd KI(m, n);
  KI << s.K, Eigen::MatrixXd::Identity(m, m);
  EXPECT_LE((s.G - KI * rf.T).norm(), 10 * n * kEps * s.G.norm());
  EXPECT_LE((s.G * B - rf.B2).norm(), 100 * n * kEps * s.G.norm() * B.norm());

  // Sliding poles eig(A11 − A12 K) computed here: stable, and those reported.
  const Eigen::MatrixXd Lambda1 = rf.A11 - rf.A12 * s.K;
  const Eigen::VectorXcd poles = smc::test::ref::eigenvalues(Lambda1);
  EXPECT_LT(poles.real().maxCoeff(), 0.0);
  EXPECT_LE(multiset_distance(poles, s.sliding_poles), 1e-8 * (1.0 + Lambda1.norm()));

  // Riccati residual diagnostic.
  const double res = diagnostic(s, "riccati_residual");
  EXPECT_LE(res, std::max(kNewtonStop, kC * rd * kEps));
  EXPECT_GE(diagnostic(s, "newton_steps"), 0.0);
  EXPECT_NEAR(diagnostic(s, "q_min_eigenvalue"), min_eig(Q), 1e-12 * Q.norm());

  // P is symmetric, positive definite (Q ≻ 0), and it is the cost matrix of K.
  const Weights w = partition(rf, Q);
  const Eigen::MatrixXd P = s.riccati_P;
  EXPECT_LE((P - P.transpose()).norm(), 10 * rd * kEps * P.norm());
  EXPECT_GT(min_eig(P), 0.0);
  const Eigen::MatrixXd PK = cost_matrix(rf, w, s.K);
  EXPECT_LE((PK - P).norm(), 1e-8 * P.norm());

  // Optimality: every other stabilizing gain costs at least as much, P_K' − P_K ⪰ 0 (exactly:
  // it solves a Lyapunov equation with right-hand side (K' − K)ᵀ Q22 (K' − K)), and the first
  // variation of trace(P) at K vanishes.
  const double f0 = PK.trace();
  int perturbed = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::MatrixXd dir = randn(gen, m, r);
    for (const double size : {1e-3, 1e-1}) {
      const double eps = size * (1.0 + s.K.norm()) / dir.norm();
      const Eigen::MatrixXd Kp = s.K + eps * dir;
      const Eigen::MatrixXd Km = s.K - eps * dir;
      if (max_real(rf.A11 - rf.A12 * Kp) >= 0.0 || max_real(rf.A11 - rf.A12 * Km) >= 0.0) continue;
      ++perturbed;
      const Eigen::MatrixXd Pp = cost_matrix(rf, w, Kp);
      const Eigen::MatrixXd Pm = cost_matrix(rf, w, Km);
      const double fp = Pp.trace(), fm = Pm.trace();
      EXPECT_GT(fp, f0) << "size " << size;
      EXPECT_GT(fm, f0) << "size " << size;
      EXPECT_GE(min_eig(Pp - PK), -1e-9 * P.norm()) << "size " << size;
      if (size == 1e-3) {
        // f(±ε) = f0 + g ε + c ε² + O(ε³): at a minimum g = 0, so the odd part is O(ε³), well
        // below the even part c ε². A non-optimal K would have |g ε| ≫ c ε².
        EXPECT_LE(std::abs(fp - fm), 0.05 * (fp + fm - 2.0 * f0)) << fp << " " << fm << " " << f0;
      }
    }
  }
  EXPECT_GT(perturbed, 0);
  return res / (rd * kEps);
}

TEST(LqrDesigner, RandomSystemsWithIdentityWeight) {
  std::mt19937 gen(314);
  double worst = 0.0;
  const int sizes[][2] = {{2, 1}, {3, 1}, {4, 2}, {6, 2}, {9, 3}, {15, 4}, {30, 6}, {60, 6}};
  for (const auto& size : sizes) {
    const int n = size[0], m = size[1];
    SCOPED_TRACE("n=" + std::to_string(n) + " m=" + std::to_string(m));
    const Eigen::MatrixXd A = randn(gen, n, n) / std::sqrt(static_cast<double>(n));
    const Eigen::MatrixXd B = randn(gen, n, m);
    worst = std::max(worst, check_design(A, B, Eigen::MatrixXd::Identity(n, n), gen));
  }
  RecordProperty("worst_riccati_residual_over_r_eps", std::to_string(worst));
}

TEST(LqrDesigner, RandomSystemsWithGeneralWeight) {
  std::mt19937 gen(271);
  const int sizes[][2] = {{3, 1}, {5, 2}, {8, 3}, {20, 4}};
  for (const auto& size : sizes) {
    const int n = size[0], m = size[1];
    SCOPED_TRACE("n=" + std::to_string(n) + " m=" + std::to_string(m));
    const Eigen::MatrixXd A = randn(gen, n, n) / std::sqrt(static_cast<double>(n));
    const Eigen::MatrixXd B = randn(gen, n, m);
    const Eigen::MatrixXd C = randn(gen, n, n);
    const Eigen::MatrixXd Q = C.transpose() * C + 0.5 * Eigen::MatrixXd::Identity(n, n);
    check_design(A, B, Q, gen);
  }
}

TEST(LqrDesigner, EdwardsSpurgeonPlants) {
  const nlohmann::json data = test::load_json("es_plants.json");
  std::mt19937 gen(1);
  double worst = 0.0;
  int designed = 0;
  for (const auto& [name, plant] : data["plants"].items()) {
    SCOPED_TRACE(name);
    const Eigen::MatrixXd A = test::to_matrix(plant["A"]);
    const Eigen::MatrixXd B = test::to_matrix(plant["B"]);
    const Eigen::Index n = A.rows();
    // Stabilizability by the PBH rank test, computed here.
    bool stabilizable = true;
    const Eigen::VectorXcd eig = smc::test::ref::eigenvalues(A);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (eig(i).real() < 0) continue;
      Eigen::MatrixXcd pbh(n, n + B.cols());
      pbh << A.cast<std::complex<double>>() - eig(i) * Eigen::MatrixXcd::Identity(n, n),
          B.cast<std::complex<double>>();
      const Eigen::VectorXd sv = smc::test::ref::singular_values(pbh);
      if (sv(n - 1) < 1e-10 * sv(0)) stabilizable = false;
    }
    if (!stabilizable) {
      EXPECT_THROW(LqrDesigner(Eigen::MatrixXd::Identity(n, n)).design(linalg::regular_form(A, B)),
                   CareError);
      continue;
    }
    worst = std::max(worst, check_design(A, B, Eigen::MatrixXd::Identity(n, n), gen));
    ++designed;
  }
  EXPECT_GE(designed, 5);
  RecordProperty("designed", designed);
  RecordProperty("worst_riccati_residual_over_r_eps", std::to_string(worst));
}

TEST(LqrDesigner, ScalarMultipleOfQGivesTheSameSurface) {
  std::mt19937 gen(9);
  for (const int n : {3, 6, 12}) {
    const int m = 1 + n / 6;
    SCOPED_TRACE("n=" + std::to_string(n));
    const Eigen::MatrixXd A = randn(gen, n, n);
    const Eigen::MatrixXd B = randn(gen, n, m);
    const linalg::RegularForm rf = linalg::regular_form(A, B);
    const Eigen::MatrixXd C = randn(gen, n, n);
    const Eigen::MatrixXd Q = C.transpose() * C + Eigen::MatrixXd::Identity(n, n);
    const Surface s1 = LqrDesigner(Q).design(rf);
    // Extreme scales too: the designer normalizes Q, so 1e-300·Q and 1e300·Q are no harder.
    for (const double c : {1e-300, 1e-3, 7.0, 250.0, 1e300}) {
      const Surface sc = LqrDesigner(c * Q).design(rf);
      // (G B)⁻¹ G, free of the regular form's sign choices.
      const Eigen::MatrixXd U1 = smc::test::ref::solve_columns(s1.G * B, s1.G);
      const Eigen::MatrixXd Uc = smc::test::ref::solve_columns(sc.G * B, sc.G);
      EXPECT_LE((U1 - Uc).norm(), 1e-9 * U1.norm()) << "c = " << c;
      // The Riccati solution scales with Q.
      EXPECT_LE((sc.riccati_P / c - s1.riccati_P).norm(), 1e-9 * s1.riccati_P.norm());
    }
  }
}

TEST(LqrDesigner, SurfaceDoesNotDependOnTheRegularFormSigns) {
  // Flipping the sign of rows of T (another valid regular form) leaves (G B)⁻¹ G unchanged.
  std::mt19937 gen(12);
  const Eigen::MatrixXd A = randn(gen, 6, 6);
  const Eigen::MatrixXd B = randn(gen, 6, 2);
  const linalg::RegularForm rf = linalg::regular_form(A, B);
  linalg::RegularForm flipped = rf;
  Eigen::VectorXd signs(6);
  signs << 1, -1, -1, 1, -1, 1;
  flipped.T = signs.asDiagonal() * rf.T;
  const Eigen::MatrixXd TA = flipped.T * A * flipped.T.transpose();
  flipped.A11 = TA.topLeftCorner(4, 4);
  flipped.A12 = TA.topRightCorner(4, 2);
  flipped.A21 = TA.bottomLeftCorner(2, 4);
  flipped.A22 = TA.bottomRightCorner(2, 2);
  flipped.B2 = signs.tail(2).asDiagonal() * rf.B2;
  const LqrDesigner designer(Eigen::MatrixXd::Identity(6, 6));
  const Surface s1 = designer.design(rf);
  const Surface s2 = designer.design(flipped);
  const Eigen::MatrixXd U1 = smc::test::ref::solve_columns(s1.G * B, s1.G);
  const Eigen::MatrixXd U2 = smc::test::ref::solve_columns(s2.G * B, s2.G);
  EXPECT_LE((U1 - U2).norm(), 1e-10 * U1.norm());
  EXPECT_LE(multiset_distance(s1.sliding_poles, s2.sliding_poles), 1e-10);
}

TEST(LqrDesigner, UnstabilizablePlantThrowsCareError) {
  // Mode 1.5 is unreachable; the reduced pair (A11, A12) inherits it.
  Eigen::MatrixXd A = Eigen::Vector3d(1.5, -1.0, -2.0).asDiagonal();
  Eigen::MatrixXd B(3, 1);
  B << 0.0, 1.0, 1.0;
  const linalg::RegularForm rf = linalg::regular_form(A, B);
  try {
    LqrDesigner(Eigen::MatrixXd::Identity(3, 3)).design(rf);
    FAIL() << "expected CareError";
  } catch (const CareError& e) {
    EXPECT_EQ(e.kind(), CareError::Kind::kUnstabilizable) << e.what();
  }
}

TEST(LqrDesigner, BadWeightsAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Non-square and empty.
  EXPECT_THROW(LqrDesigner(Eigen::MatrixXd::Identity(3, 4)), InvalidArgument);
  EXPECT_THROW(LqrDesigner(Eigen::MatrixXd(0, 0)), InvalidArgument);
  const std::string sq = message_of([] { LqrDesigner(Eigen::MatrixXd::Identity(3, 4)); });
  EXPECT_NE(sq.find("square"), std::string::npos) << sq;
  EXPECT_NE(sq.find("3x4"), std::string::npos) << sq;
  // Asymmetric.
  Eigen::MatrixXd asym = Eigen::MatrixXd::Identity(3, 3);
  asym(0, 2) = 0.5;
  EXPECT_THROW(LqrDesigner{asym}, InvalidArgument);
  const std::string am = message_of([&] { LqrDesigner{asym}; });
  EXPECT_NE(am.find("symmetric"), std::string::npos) << am;
  // Indefinite, naming the smallest eigenvalue; semidefinite is not enough either.
  const Eigen::MatrixXd indefinite = Eigen::Vector3d(1.0, -2.0, 3.0).asDiagonal();
  EXPECT_THROW(LqrDesigner{indefinite}, InvalidArgument);
  const std::string im = message_of([&] { LqrDesigner{indefinite}; });
  EXPECT_NE(im.find("positive definite"), std::string::npos) << im;
  EXPECT_NE(im.find("-2"), std::string::npos) << im;
  EXPECT_THROW(LqrDesigner{Eigen::MatrixXd(Eigen::Vector3d(1.0, 0.0, 3.0).asDiagonal())},
               InvalidArgument);
  // Non-finite.
  Eigen::MatrixXd withnan = Eigen::MatrixXd::Identity(3, 3);
  withnan(1, 1) = nan;
  EXPECT_THROW(LqrDesigner{withnan}, InvalidArgument);
  const std::string nm = message_of([&] { LqrDesigner{withnan}; });
  EXPECT_NE(nm.find("NaN"), std::string::npos) << nm;
  // Wrong size for the plant.
  std::mt19937 gen(2);
  const linalg::RegularForm rf = linalg::regular_form(randn(gen, 4, 4), randn(gen, 4, 1));
  const LqrDesigner three(Eigen::MatrixXd::Identity(3, 3));
  EXPECT_EQ(three.Q(), Eigen::MatrixXd::Identity(3, 3));
  EXPECT_THROW(three.design(rf), InvalidArgument);
  const std::string wm = message_of([&] { three.design(rf); });
  EXPECT_NE(wm.find("4 states"), std::string::npos) << wm;
}

}  // namespace lqr_designer_test
}  // namespace
}  // namespace smc

namespace smc {
namespace {
namespace lqr_discrete_test {

// The sampled reduced system's optimum by value iteration of the Riccati difference equation
// (independent of linalg::dare), from P = 0 until it stops changing.
Eigen::MatrixXd value_iteration_gain(const linalg::RegularForm& rf, const Eigen::MatrixXd& Qt) {
  const Eigen::Index m = rf.m(), r = rf.n() - m;
  const Eigen::MatrixXd Q11 = Qt.topLeftCorner(r, r), Q12 = Qt.topRightCorner(r, m),
                        Q22 = Qt.bottomRightCorner(m, m);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(r, r), K;
  for (int k = 0; k < 200000; ++k) {
    const Eigen::MatrixXd S = Q22 + rf.A12.transpose() * P * rf.A12;
    K = test::ref::inverse(S) * (rf.A12.transpose() * P * rf.A11 + Q12.transpose());
    const Eigen::MatrixXd next =
        Q11 + rf.A11.transpose() * P * rf.A11 - (rf.A11.transpose() * P * rf.A12 + Q12) * K;
    const double change = (next - P).norm() / std::max(1.0, next.norm());
    P = 0.5 * (next + next.transpose());
    if (change < 1e-15) break;
  }
  return K;
}

// The discrete LQR surface minimizes Σ xᵀ Q x over the sampled sliding motion: its K is the
// value iteration's, its sampled poles eig(Φ11 − Φ12 K) lie inside the unit circle, and the
// chain's surface (re-expressed on the continuous regular form) is the same surface.
TEST(LqrDesignerDiscrete, IsTheSampledOptimumOnTheAircraftAndRandomPlants) {
  std::vector<LinearModel> plants = {test::aircraft_model()};
  std::mt19937 rng(3);
  for (int i = 0; i < 4; ++i) {
    LinearModel m;
    m.A = test::randn(rng, 5, 5) / std::sqrt(5.0);
    m.B = test::randn(rng, 5, 2);
    m.state_names = {"x1", "x2", "x3", "x4", "x5"};
    m.input_names = {"u1", "u2"};
    plants.push_back(m);
  }
  for (const LinearModel& model : plants) {
    for (const double T : {0.005, 0.02}) {
      SCOPED_TRACE("n = " + std::to_string(model.A.rows()) + ", T = " + std::to_string(T));
      const Eigen::Index n = model.A.rows(), m = model.B.cols();
      // Φ, Γ from Eigen's own matrix exponential of the augmented matrix.
      Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
      M.topLeftCorner(n, n) = model.A * T;
      M.topRightCorner(n, m) = model.B * T;
      const Eigen::MatrixXd E = test::ref::expm(M);
      const linalg::RegularForm rf =
          linalg::regular_form(E.topLeftCorner(n, n), E.topRightCorner(n, m));
      const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
      const LqrDesigner designer(Q);
      const Surface s = designer.design_discrete(rf, T);
      const Eigen::MatrixXd K = value_iteration_gain(rf, rf.T * Q * rf.T.transpose());
      EXPECT_LE((s.K - K).norm(), 1e-8 * std::max(1.0, K.norm()));
      for (const std::complex<double>& z : s.sliding_poles) EXPECT_LT(std::abs(z), 1.0);
      const Eigen::VectorXcd want = test::ref::eigenvalues(rf.A11 - rf.A12 * K);
      EXPECT_LT(test::pole_error(want, s.sliding_poles), 1e-8);
      // The chain re-expresses it on the continuous regular form: the same surface, (G B)⁻¹ G.
      DesignOptions options;
      options.surface_period = T;
      const std::unique_ptr<ReachingLaw> law =
          make_exponential_reaching(Eigen::VectorXd::Ones(m), Eigen::VectorXd::Constant(m, 2.0));
      const Design d = design_controller(model, designer, *law, options);
      Eigen::MatrixXd KI(m, n);
      KI << K, Eigen::MatrixXd::Identity(m, m);
      const Eigen::MatrixXd Gd = KI * rf.T;
      const Eigen::MatrixXd unit = test::ref::inverse(Eigen::MatrixXd(Gd * model.B)) * Gd;
      EXPECT_LE((d.G_unit - unit).norm(), 1e-8 * unit.norm());
      EXPECT_EQ(d.surface.sample_period, T);
      EXPECT_LT(test::pole_error(want, d.surface.discrete_poles), 1e-8);
    }
  }
}

}  // namespace lqr_discrete_test
}  // namespace
}  // namespace smc
