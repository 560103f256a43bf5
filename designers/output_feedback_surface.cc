// Output-feedback sliding surfaces s = F C x: the canonical form, the construction and the
// realisability test (smc/designers/output_feedback.h); the designer is output_feedback/.
#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/designers/designers.h>
#include <smc/designers/output_feedback.h>
#include <smc/designers/sliding_poles.h>
#include <smc/linalg/ctrb.h>
#include <smc/linalg/pinv.h>
#include <smc/linalg/place.h>
#include <smc/linalg/schur.h>
#include <smc/linalg/svd.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>
#include "output_feedback_detail.h"

namespace smc {

namespace {

using Complex = std::complex<double>;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXcd;

constexpr const char* kName = "output_feedback";
using detail::output_feedback::pole_items;
using detail::output_feedback::random_observer_gain;
using detail::output_feedback::scale_of;
using detail::output_feedback::split_poles;

constexpr int kLAttempts = 20;  // Choices of L tried when the construction fails for one.

DesignError surface_error(const std::string& what) {
  return DesignError(DesignError::Stage::kSurface, std::string(kName) + ": " + what);
}

std::string size_text(const MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

std::string values_text(const Eigen::VectorXd& v) {
  std::string s;
  for (Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v(i), 4);
  return s;
}

std::string list_text(const VectorXcd& v) {
  return v.size() == 0 ? std::string("none") : format_complex_list(v, 6);
}

// An orthonormal basis of the orthogonal complement of range(M) (M of full column rank):
// the last columns of the Householder Q of M.
MatrixXd complement_basis(const MatrixXd& M) {
  if (M.cols() == 0) return MatrixXd::Identity(M.rows(), M.rows());
  const Eigen::HouseholderQR<MatrixXd> qr(M);
  const MatrixXd Q = qr.householderQ();
  return Q.rightCols(M.rows() - M.cols());
}

// An orthonormal basis of range(M) (M of full column rank): the first columns of Q.
MatrixXd range_basis(const MatrixXd& M) {
  const Eigen::HouseholderQR<MatrixXd> qr(M);
  const MatrixXd Q = qr.householderQ();
  return Q.leftCols(M.cols());
}

// An orthonormal basis (columns) of the observable subspace of (F, H): the Krylov space
// span{Hᵀ, Fᵀ Hᵀ, ...} grown block by block (the staircase of obsvf), a direction kept while
// its singular value exceeds 1e-10 of the scale.
MatrixXd observable_basis(const MatrixXd& F, const MatrixXd& H) {
  const Index q = F.rows();
  MatrixXd basis(q, 0);
  if (q == 0 || H.rows() == 0) return basis;
  const double tol = 1e-10 * std::max({1.0, F.norm(), H.norm()});
  MatrixXd block = H.transpose();
  while (basis.cols() < q && block.cols() > 0) {
    if (basis.cols() > 0) {
      block -= basis * (basis.transpose() * block);
      block -= basis * (basis.transpose() * block);  // Twice is enough (Kahan).
    }
    const linalg::Svd s = linalg::svd(block);
    Index k = 0;
    while (k < s.S.size() && s.S(k) > tol) ++k;
    if (k == 0) break;
    k = std::min(k, q - basis.cols());
    MatrixXd grown(q, basis.cols() + k);
    grown << basis, s.U.leftCols(k);
    basis = grown;
    block = F.transpose() * s.U.leftCols(k);
  }
  return basis;
}

VectorXcd concat(const VectorXcd& a, const VectorXcd& b) {
  VectorXcd c(a.size() + b.size());
  c << a, b;
  return c;
}

// max over `wanted` of the distance to a distinct nearest entry of `got`, relative to
// max(1, |wanted|); infinity when the sizes differ.
double match_error(const VectorXcd& wanted, const VectorXcd& got) {
  if (wanted.size() != got.size()) return std::numeric_limits<double>::infinity();
  std::vector<bool> used(static_cast<std::size_t>(got.size()), false);
  double worst = 0.0;
  for (const Complex& w : wanted) {
    Index best = -1;
    for (Index j = 0; j < got.size(); ++j) {
      if (used[static_cast<std::size_t>(j)]) continue;
      if (best < 0 || std::abs(got(j) - w) < std::abs(got(best) - w)) best = j;
    }
    used[static_cast<std::size_t>(best)] = true;
    worst = std::max(worst, std::abs(got(best) - w) / scale_of(w));
  }
  return worst;
}

void check_poles(const VectorXcd& poles) {
  designer::check_finite_poles(poles, kName);
  for (const Complex& z : poles) designer::check_stable_pole(z, kName);
  (void)pole_items(poles);
}

void check_output_matrix(const MatrixXd& C) {
  if (C.rows() == 0 || C.cols() == 0) {
    throw ParameterError(kName, "C", "is empty; give a p x n output matrix (m <= p <= n)");
  }
  if (!C.allFinite()) throw ParameterError(kName, "C", "has NaN or infinite entries");
  if (C.rows() > C.cols()) {
    throw ParameterError(kName, "C",
                         "has p = " + std::to_string(C.rows()) +
                             " rows > n = " + std::to_string(C.cols()) +
                             " states: its rows are dependent; keep n of them at most");
  }
  const Index rank = linalg::rank(C, 1e-10);
  if (rank < C.rows()) {
    throw ParameterError(kName, "C",
                         "has rank " + std::to_string(rank) + " < p = " + std::to_string(C.rows()) +
                             " (singular values " + values_text(linalg::singular_values(C)) +
                             "): outputs repeat one another; drop the dependent rows");
  }
}

// A B B2 from a regular form: A = Tᵀ [A11 A12; A21 A22] T, B = Tᵀ [0; B2].
void plant_of(const linalg::RegularForm& rf, MatrixXd* A, MatrixXd* B) {
  const Index n = rf.n(), m = rf.m();
  MatrixXd Aq(n, n);
  Aq << rf.A11, rf.A12, rf.A21, rf.A22;
  MatrixXd Bq = MatrixXd::Zero(n, m);
  Bq.bottomRows(m) = rf.B2;
  *A = rf.T.transpose() * Aq * rf.T;
  *B = rf.T.transpose() * Bq;
}

}  // namespace

OutputFeedbackForm output_feedback_form(const MatrixXd& A, const MatrixXd& B, const MatrixXd& C) {
  const Index n = A.rows(), m = B.cols(), p = C.rows();
  if (n == 0 || A.cols() != n) {
    throw InvalidArgument(std::string(kName) + ": A must be square and non-empty, got " +
                          size_text(A));
  }
  if (B.rows() != n || m == 0 || m >= n) {
    throw InvalidArgument(std::string(kName) + ": B must be " + std::to_string(n) +
                          "xm with 1 <= m < n, got " + size_text(B));
  }
  if (C.cols() != n || p == 0 || p > n) {
    throw InvalidArgument(std::string(kName) + ": C must be px" + std::to_string(n) +
                          " with 1 <= p <= n, got " + size_text(C));
  }
  if (!A.allFinite() || !B.allFinite() || !C.allFinite()) {
    throw InvalidArgument(std::string(kName) + ": A, B and C must be finite");
  }
  const Index rank_b = linalg::rank(B);
  if (rank_b < m) {
    throw surface_error("rank B = " + std::to_string(rank_b) + " < m = " + std::to_string(m) +
                        " (singular values " + values_text(linalg::singular_values(B)) +
                        "): inputs act in the same direction; merge the dependent inputs");
  }
  const Index rank_c = linalg::rank(C, 1e-10);
  if (rank_c < p) {
    throw surface_error("rank C = " + std::to_string(rank_c) + " < p = " + std::to_string(p) +
                        " (singular values " + values_text(linalg::singular_values(C)) +
                        "): outputs repeat one another; drop the dependent outputs");
  }
  if (p < m) {
    throw surface_error("p = " + std::to_string(p) + " outputs < m = " + std::to_string(m) +
                        " inputs, so rank(C B) < m and no F makes F C B invertible: measure at "
                        "least one output per input");
  }
  const MatrixXd CB = C * B;
  const Index rank_cb = linalg::rank(CB, 1e-10);
  if (rank_cb < m) {
    throw surface_error(
        "rank(C B) = " + std::to_string(rank_cb) + " < m = " + std::to_string(m) +
        " (singular values of C B: " + values_text(linalg::singular_values(CB)) +
        "): F C B is singular for every F, so no output surface has an equivalent control; some "
        "input reaches the outputs only through integrators: measure a state every input drives "
        "directly (e.g. the actuator states)");
  }

  OutputFeedbackForm f;
  // Tp = [E ᵀ Q1]: the last m columns span range(C B).
  const MatrixXd E = complement_basis(CB).transpose();  // (p−m)×p, E C B = 0.
  f.Tp.resize(p, p);
  f.Tp << E.transpose(), range_basis(CB);
  // ξ0 = [N0 x; Tpᵀ y] with N0 = ncᵀ (I − B (C B)⁺ C): N0 B = 0, C nc = 0.
  const MatrixXd nc = complement_basis(C.transpose());  // n×(n−p)
  const MatrixXd N0 = nc.transpose() * (MatrixXd::Identity(n, n) - B * linalg::pinv(CB) * C);
  MatrixXd W0(n, n);
  W0 << N0, f.Tp.transpose() * C;
  const MatrixXd W0_inv = W0.partialPivLu().inverse();
  const MatrixXd A0 = W0 * A * W0_inv;
  const Index u = n - p;  // Unmeasured coordinates.
  const MatrixXd A1111 = A0.topLeftCorner(u, u);
  const MatrixXd A1121 = A0.block(u, 0, p - m, u);
  // Observable part of (A1111, A1121) last, its unobservable part (the zeros) first.
  const MatrixXd Vo = observable_basis(A1111, A1121);
  MatrixXd V(u, u);
  if (u > 0) V << complement_basis(Vo), Vo;
  f.r = u - Vo.cols();
  MatrixXd D = MatrixXd::Identity(n, n);
  D.topLeftCorner(u, u) = V.transpose();
  f.W = D * W0;
  f.W_inv = W0_inv * D.transpose();
  f.A = f.W * A * f.W_inv;
  f.B = f.W * B;
  f.B.topRows(n - m).setZero();  // Exactly zero in exact arithmetic (N0 B = 0, E C B = 0).
  f.invariant_zeros = VectorXcd(f.r);
  if (f.r > 0) {
    f.invariant_zeros = linalg::sorted_by_real_part(
        Eigen::EigenSolver<MatrixXd>(f.A.topLeftCorner(f.r, f.r), false).eigenvalues());
  }
  const double tol = 1e-10 * std::max(1.0, A.norm());
  std::vector<Complex> unstable;
  for (const Complex& z : f.invariant_zeros) {
    if (!(z.real() < -tol)) unstable.push_back(z);
  }
  if (!unstable.empty()) {
    throw surface_error(
        "(A, B, C) has invariant zero(s) " + format_complex_list(unstable, 6) +
        " with Re >= 0 (all " + std::to_string(f.r) + ": " + list_text(f.invariant_zeros) +
        "): every output surface keeps the invariant zeros among its sliding poles, so the "
        "sliding motion would not be stable; measure other outputs (C) so that the zeros are "
        "stable");
  }
  return f;
}

OutputFeedbackSurface output_feedback_surface(const MatrixXd& A, const MatrixXd& B,
                                              const MatrixXd& C, const VectorXcd& poles) {
  OutputFeedbackSurface s;
  s.form = output_feedback_form(A, B, C);
  const OutputFeedbackForm& f = s.form;
  const Index n = A.rows(), m = B.cols(), p = C.rows(), r = f.r;
  const Index a = n - p - r, q = p - m, N = a + q;
  check_poles(poles);
  if (poles.size() != N) {
    throw ParameterError(kName, "poles",
                         std::to_string(poles.size()) +
                             " given, but the design places N = n - m - r = " + std::to_string(N) +
                             " (n = " + std::to_string(n) + ", m = " + std::to_string(m) +
                             ", r = " + std::to_string(r) + " invariant zeros: " +
                             list_text(f.invariant_zeros) + ", which are the other sliding poles)" +
                             (N == 0 ? "; leave poles out" : "; a [re, im] entry counts as two"));
  }
  if (N > 0 && m <= a) {
    throw surface_error(
        "the reduced static output-feedback problem has N = n - m - r = " + std::to_string(N) +
        " states, m = " + std::to_string(m) + " inputs and p - m = " + std::to_string(q) +
        " outputs, and Kimura's condition m + (p - m) > N fails (" + std::to_string(m + q) +
        " <= " + std::to_string(N) + ", i.e. p + m + r = " + std::to_string(p + m + r) +
        " <= n = " + std::to_string(n) +
        "): static output feedback cannot in general place (or even stabilise) its poles. "
        "Measure more outputs: p >= n - m - r + 1 = " +
        std::to_string(n - m - r + 1) +
        " makes every pole placeable; or use a dynamic compensator (the toolbox's comrobs)");
  }
  split_poles(poles, a, &s.placed_through_L, &s.placed_through_K);

  // Blocks of the canonical form: ξ = [ξu (r); ξo (a); ξy (q); ξm (m)].
  const Index o = r, y = n - p, mm = n - m;
  const MatrixXd A22o = f.A.block(o, o, a, a);
  const MatrixXd A21o = f.A.block(y, o, q, a);
  const MatrixXd A122m = f.A.block(o, y, a, q);
  const MatrixXd A22m = f.A.block(y, y, q, q);
  const MatrixXd A1221 = f.A.block(o, mm, a, m);
  const MatrixXd A1222 = f.A.block(y, mm, q, m);

  // L: eig(A22o + L A21o) = placed_through_L, on the dual pair; then K for that L. When the
  // construction's generic conditions fail for one L, other eigenvectors of the L block (drawn
  // at random in their achievable subspaces, reproducibly) give other L with the same poles.
  const bool L_unique = a == 0 || q <= 1;
  const int attempts = L_unique ? 1 : kLAttempts;
  std::mt19937 gen(20240612u);
  std::string failure;
  bool done = false;
  MatrixXd K;
  for (int attempt = 0; attempt < attempts && !done; ++attempt) {
    s.L = MatrixXd::Zero(a, q);
    if (a > 0 && attempt == 0) {
      try {
        s.L = -linalg::place(A22o.transpose(), A21o.transpose(), s.placed_through_L).K.transpose();
      } catch (const DesignError& e) {
        throw surface_error("placing " + list_text(s.placed_through_L) +
                            " as eig(A22o + L A21o): " + e.what());
      } catch (const InvalidArgument& e) {
        throw ParameterError(kName, "poles",
                             "the " + std::to_string(a) + " poles placed through L (" +
                                 list_text(s.placed_through_L) +
                                 ", on p - m = " + std::to_string(q) + " outputs): " + e.what());
      }
    } else if (a > 0) {
      if (!random_observer_gain(A22o, A21o, s.placed_through_L, gen, &s.L)) continue;
    }
    // M K = R makes the similarity [I L; 0 I] block triangular.
    const MatrixXd M = A1221 + s.L * A1222;
    const MatrixXd R = A122m + s.L * A22m - (A22o + s.L * A21o) * s.L;
    MatrixXd K0 = MatrixXd::Zero(m, q);
    MatrixXd Nz = MatrixXd::Identity(m, m);
    if (a > 0) {
      const Eigen::VectorXd sv = linalg::singular_values(M);
      const double scale = std::max({1.0, A1221.norm(), (s.L * A1222).norm()});
      if (!(sv(a - 1) > 1e-10 * scale)) {
        failure = "the construction needs M = A1221 + L A1222 (" + size_text(M) +
                  ") of rank a = " + std::to_string(a) + ", and its singular values are " +
                  values_text(sv);
        continue;
      }
      K0 = linalg::pinv(M) * R;
      Nz = complement_basis(M.transpose());  // m×(m−a), M Nz = 0.
    }
    K = K0;
    if (q > 0) {
      const MatrixXd X = A22m - A21o * s.L - A1222 * K0;
      const MatrixXd Bz = A1222 * Nz;
      try {
        K += Nz * linalg::place(X, Bz, s.placed_through_K).K;
      } catch (const DesignError& e) {
        failure = "placing " + list_text(s.placed_through_K) + " as eig(X - A1222 Nz Z) (" +
                  std::to_string(q) + " modes, m - a = " + std::to_string(m - a) +
                  " inputs) is not possible: " + e.what();
        continue;
      } catch (const InvalidArgument& e) {
        throw ParameterError(kName, "poles",
                             "the " + std::to_string(q) + " poles placed through K (" +
                                 list_text(s.placed_through_K) + ", with m - a = " +
                                 std::to_string(m - a) + " inputs): " + e.what());
      }
    }
    done = true;
  }
  if (!done) {
    throw surface_error(
        failure + " (tried " + plural(attempts, "choice") +
        " of L with eig(A22o + L A21o) = " + list_text(s.placed_through_L) +
        "): the triple is not generic for this construction. Measure more outputs (with p = n - r "
        "= " +
        std::to_string(n - r) +
        " there is no L block, and the placement needs only (A, B) controllable), or order the "
        "poles so that others go to the L block");
  }
  s.K = K;
  MatrixXd KI(m, p);
  KI << K, MatrixXd::Identity(m, m);
  s.F = KI * f.Tp.transpose();
  s.G = s.F * C;

  // The reduced closed loop Ã − A122 K C̃ against the requested poles.
  if (N > 0) {
    MatrixXd At(N, N);
    At << A22o, A122m, A21o, A22m;
    MatrixXd B122(N, m);
    B122 << A1221, A1222;
    MatrixXd Ct = MatrixXd::Zero(q, N);
    Ct.rightCols(q) = MatrixXd::Identity(q, q);
    const VectorXcd got = Eigen::EigenSolver<MatrixXd>(At - B122 * K * Ct, false).eigenvalues();
    s.max_pole_error = match_error(concat(s.placed_through_L, s.placed_through_K), got);
  }
  s.sliding_poles = linalg::sorted_by_real_part(concat(f.invariant_zeros, poles));
  return s;
}

OutputRealisability output_realisability(const MatrixXd& C, const MatrixXd& L, double tol) {
  if (C.cols() != L.cols()) {
    throw InvalidArgument("output_realisability: C is " + size_text(C) + " and L is " +
                          size_text(L) + ": they need the same number of columns (states)");
  }
  if (!C.allFinite() || !L.allFinite()) {
    throw InvalidArgument("output_realisability: C and L must be finite");
  }
  OutputRealisability out;
  out.Kc = L * linalg::pinv(C);
  const double norm = L.norm();
  out.residual = norm > 0.0 ? (L - out.Kc * C).norm() / norm : 0.0;
  out.realisable = out.residual <= tol;
  return out;
}

namespace detail::output_feedback {

std::string size_text(const MatrixXd& M) {
  return smc::size_text(M);
}
std::string list_text(const VectorXcd& v) {
  return smc::list_text(v);
}
double match_error(const VectorXcd& wanted, const VectorXcd& got) {
  return smc::match_error(wanted, got);
}
void check_poles(const VectorXcd& poles) {
  smc::check_poles(poles);
}
void check_output_matrix(const MatrixXd& C) {
  smc::check_output_matrix(C);
}
void plant_of(const linalg::RegularForm& rf, MatrixXd* A, MatrixXd* B) {
  smc::plant_of(rf, A, B);
}

}  // namespace detail::output_feedback

}  // namespace smc
