#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/linalg/ctrb.h>
#include <smc/linalg/dare.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/schur.h>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "factor.h"

namespace smc::linalg {

namespace {

using Complex = std::complex<double>;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kMaxDoublings = 100;   // SDA converges quadratically: 5 to 30 steps in practice.
constexpr int kMaxNewtonSteps = 40;  // Per Newton phase (refinement, Hewer's iteration).
constexpr double kRefineTolerance = 1e-13;  // Refine while the residual is above this.
constexpr double kAcceptResidual = 1e-10;   // A residual above this is a failure.

Eigen::MatrixXd symmetric_part(const Eigen::MatrixXd& M) {
  return 0.5 * (M + M.transpose());
}

std::string size_of(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

// The data of the DARE, N filled with zeros when empty.
struct Problem {
  Eigen::MatrixXd A, B, Q, R, N;
};

Problem checked_problem(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                        const Eigen::MatrixXd& N, const std::string& who) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || n == 0) throw InvalidArgument(who + ": A must be square, got " + size_of(A));
  if (B.rows() != n || B.cols() == 0) {
    throw InvalidArgument(who + ": B must have " + std::to_string(n) + " rows, got " + size_of(B));
  }
  const Eigen::Index m = B.cols();
  const std::string nn = std::to_string(n) + "x" + std::to_string(n);
  const std::string mm = std::to_string(m) + "x" + std::to_string(m);
  if (Q.rows() != n || Q.cols() != n) {
    throw InvalidArgument(who + ": Q must be " + nn + ", got " + size_of(Q));
  }
  if (R.rows() != m || R.cols() != m) {
    throw InvalidArgument(who + ": R must be " + mm + ", got " + size_of(R));
  }
  const bool no_cross = N.size() == 0;
  if (!no_cross && (N.rows() != n || N.cols() != m)) {
    throw InvalidArgument(who + ": N must be " + std::to_string(n) + "x" + std::to_string(m) +
                          " (or empty for none), got " + size_of(N));
  }
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite() || !N.allFinite()) {
    throw InvalidArgument(who + ": A, B, Q, R or N has NaN or infinite entries");
  }
  if ((Q - Q.transpose()).norm() > 1e-12 * std::max(1.0, Q.norm())) {
    throw InvalidArgument(who + ": Q must be symmetric; use (Q + Qᵀ)/2");
  }
  if ((R - R.transpose()).norm() > 1e-12 * std::max(1.0, R.norm())) {
    throw InvalidArgument(who + ": R must be symmetric; use (R + Rᵀ)/2");
  }
  return {A, B, Q, R, no_cross ? Eigen::MatrixXd(Eigen::MatrixXd::Zero(n, m)) : N};
}

// R = L Lᵀ. @throws InvalidArgument unless R is positive definite.
detail::Cholesky cholesky_of_r(const Eigen::MatrixXd& R) {
  detail::Cholesky factor(R);
  if (!factor.positive_definite()) {
    throw InvalidArgument("dare: R must be positive definite; its smallest eigenvalue is " +
                          format_number(eigenvalues(R).real().minCoeff()));
  }
  return factor;
}

// The Riccati operator at X and the gain K(X) that goes with it.
struct Evaluation {
  Eigen::MatrixXd residual;  // AᵀXA − X − (AᵀXB + N) S⁻¹ (BᵀXA + Nᵀ) + Q, S = R + BᵀXB.
  Eigen::MatrixXd K;         // S⁻¹ (BᵀXA + Nᵀ).
  double normalized = 0.0;  // dare_residual(); NaN or ∞ when S is singular.
};

Evaluation evaluate(const Problem& p, const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd XA = X * p.A;
  const Eigen::MatrixXd XB = X * p.B;
  const Eigen::MatrixXd S = p.R + p.B.transpose() * XB;
  const Eigen::MatrixXd right = p.B.transpose() * XA + p.N.transpose();
  const Eigen::MatrixXd left = p.A.transpose() * XB + p.N;
  Evaluation ev;
  ev.K = detail::Lu<double>(S).solve(right);
  const Eigen::MatrixXd term = left * ev.K;
  ev.residual = p.A.transpose() * XA - X - term + p.Q;
  const double xn = X.norm();
  const double denom = p.Q.norm() + xn + p.A.squaredNorm() * xn + term.norm();
  ev.normalized = denom > 0.0 ? ev.residual.norm() / denom : ev.residual.norm();
  return ev;
}

// Δ with Acᵀ Δ Ac − Δ + C = 0 (a Stein equation). With Ac = U S Uᴴ (complex Schur) and
// Y = Uᴴ Δ U it is Sᴴ Y S − Y = −Uᴴ C U; column k of Y solves the lower triangular system
// (S_kk Sᴴ − I) y_k = −f_k − Sᴴ Σ_{j<k} y_j S_jk. Empty when λᵢ λⱼ* = 1 for two eigenvalues of Ac.
std::optional<Eigen::MatrixXd> solve_stein(const Eigen::MatrixXd& Ac, const Eigen::MatrixXd& C) {
  if (!Ac.allFinite() || !C.allFinite()) return std::nullopt;
  const Eigen::Index n = Ac.rows();
  OrderedSchur schur;
  try {
    schur = ordered_schur(Ac, [](Complex) { return false; });
  } catch (const Error&) {
    return std::nullopt;
  }
  const Eigen::MatrixXcd& S = schur.S;
  const Eigen::MatrixXcd& U = schur.U;
  const Eigen::MatrixXcd Sh = S.adjoint();
  const Eigen::MatrixXcd F = U.adjoint() * C.cast<Complex>() * U;
  const double tiny = 1e3 * kEps * std::max(1.0, S.cwiseAbs().maxCoeff());
  Eigen::MatrixXcd Y(n, n);
  Eigen::MatrixXcd M(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::VectorXcd rhs = -F.col(k);
    if (k > 0) rhs.noalias() -= Sh * (Y.leftCols(k) * S.col(k).head(k));
    M = S(k, k) * Sh;
    M.diagonal().array() -= 1.0;
    if (M.diagonal().cwiseAbs().minCoeff() <= tiny) return std::nullopt;
    Y.col(k) = M.triangularView<Eigen::Lower>().solve(rhs);
  }
  return symmetric_part((U * Y * U.adjoint()).real());
}

// X + Δ for the Newton (Hewer) correction Acᵀ Δ Ac − Δ + Res(X) = 0, Ac = A − B K(X).
std::optional<Eigen::MatrixXd> newton_step(const Problem& p, const Eigen::MatrixXd& X,
                                           const Evaluation& ev) {
  const std::optional<Eigen::MatrixXd> delta =
      solve_stein(p.A - p.B * ev.K, symmetric_part(ev.residual));
  if (!delta) return std::nullopt;
  return symmetric_part(X + *delta);
}

// Newton steps kept only while they lower the residual, until it is below kRefineTolerance:
// one or two after an accurate doubling. Doubling is less accurate when Q does not see an
// unstable mode (outside its convergence theory, 1e-4 residuals were seen); quadratic
// convergence then takes a few more. Returns the steps kept.
int refine(const Problem& p, Eigen::MatrixXd& X, Evaluation& ev) {
  int steps = 0;
  while (steps < kMaxNewtonSteps && !(ev.normalized <= kRefineTolerance)) {
    const std::optional<Eigen::MatrixXd> candidate = newton_step(p, X, ev);
    if (!candidate) break;
    Evaluation cev = evaluate(p, *candidate);
    if (!(cev.normalized < ev.normalized)) break;
    X = *candidate;
    ev = std::move(cev);
    ++steps;
  }
  return steps;
}

// Hewer's iteration from an X whose gain K(X) stabilizes A − B K: every iterate stabilizes and
// X decreases monotonically to the stabilizing solution. Returns the steps, or nullopt when it
// does not settle within kMaxNewtonSteps.
std::optional<int> hewer(const Problem& p, Eigen::MatrixXd& X, Evaluation& ev) {
  const double n = static_cast<double>(X.rows());
  for (int step = 0; step < kMaxNewtonSteps; ++step) {
    if (ev.normalized <= kRefineTolerance) return step;
    const std::optional<Eigen::MatrixXd> next = newton_step(p, X, ev);
    if (!next) return std::nullopt;
    const double change = (*next - X).norm();
    X = *next;
    ev = evaluate(p, X);
    if (change <= 10.0 * n * kEps * X.norm()) return step + 1;
  }
  return std::nullopt;
}

// Structure-preserving doubling (Chu, Fan and Lin 2005) for X = Aᵀ X (I + G X)⁻¹ A + H:
//   W = I + G_k H_k,  A_{k+1} = A_k W⁻¹ A_k,  G_{k+1} = G_k + A_k W⁻¹ G_k A_kᵀ,
//   H_{k+1} = H_k + A_kᵀ H_k W⁻¹ A_k.
// H_k converges quadratically to the stabilizing X when (A, G) is stabilizable and (A, H)
// detectable; no inverse of A is needed. I + G H is nonsingular for G, H ⪰ 0.
struct Doubling {
  Eigen::MatrixXd X;
  int steps = 0;
  bool converged = false;
};

Doubling doubling(Eigen::MatrixXd A, Eigen::MatrixXd G, Eigen::MatrixXd H) {
  const Eigen::Index n = A.rows();
  Doubling d;
  Eigen::MatrixXd AG(n, 2 * n);
  for (; d.steps < kMaxDoublings; ++d.steps) {
    Eigen::MatrixXd W = G * H;
    W.diagonal().array() += 1.0;
    AG << A, G;
    const Eigen::MatrixXd V = detail::Lu<double>(W).solve(AG);  // [W⁻¹ A, W⁻¹ G]
    const Eigen::MatrixXd increment = symmetric_part(A.transpose() * H * V.leftCols(n));
    G = symmetric_part(G + A * V.rightCols(n) * A.transpose());
    A = (A * V.leftCols(n)).eval();
    H += increment;
    if (!H.allFinite() || !G.allFinite() || !A.allFinite()) break;
    if (increment.norm() <= kEps * H.norm()) {
      ++d.steps;
      d.converged = true;
      break;
    }
  }
  d.X = std::move(H);
  return d;
}

Eigen::VectorXcd sorted_by_modulus(Eigen::VectorXcd values) {
  std::sort(values.begin(), values.end(), [](const Complex& a, const Complex& b) {
    if (std::abs(a) != std::abs(b)) return std::abs(a) < std::abs(b);
    if (a.real() != b.real()) return a.real() < b.real();
    return a.imag() > b.imag();
  });
  return values;
}

// The solution for X when it is accurate and stabilizing.
std::optional<DareSolution> accept(const Problem& p, const Eigen::MatrixXd& X, const Evaluation& ev,
                                   int iterations) {
  if (!(ev.normalized <= kAcceptResidual)) return std::nullopt;
  DareSolution sol;
  sol.X = X;
  sol.K = ev.K;
  sol.closed_loop_poles = sorted_by_modulus(eigenvalues(p.A - p.B * ev.K));
  if (!(sol.closed_loop_poles.cwiseAbs().maxCoeff() < 1.0)) return std::nullopt;
  sol.residual = ev.normalized;
  sol.iterations = iterations;
  return sol;
}

void throw_if_unstabilizable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  std::vector<Complex> unstable_unreachable;
  const double tol = 1e-10 * std::max(1.0, A.norm());
  for (const Complex& mode : uncontrollable_modes(A, B)) {
    if (std::abs(mode) >= 1.0 - tol) unstable_unreachable.push_back(mode);
  }
  if (unstable_unreachable.empty()) return;
  std::ostringstream msg;
  msg << "dare: (A, B) is not stabilizable: the mode(s)";
  for (const Complex& mode : unstable_unreachable) msg << " " << format_complex(mode);
  msg << " are not inside the unit circle and cannot be moved by B; no stabilizing solution "
         "exists. Change the input matrix or the model";
  throw CareError(CareError::Kind::kUnstabilizable, msg.str());
}

// A mode z of At on the unit circle with Qt x = 0 for its eigenvector x is an eigenvalue of the
// symplectic pencil on the unit circle (At = A − B R⁻¹ Nᵀ, Qt = Q − N R⁻¹ Nᵀ ⪰ 0).
void throw_if_on_unit_circle(const Eigen::MatrixXd& At, const Eigen::MatrixXd& Qt,
                             bool cross_term) {
  // rank [Atᵀ − z I, c Qt] does not depend on c > 0: scale Qt to At for the PBH threshold.
  const double scale = std::max(1.0, At.norm());
  const double qn = Qt.norm();
  const Eigen::MatrixXd weight = qn > 0.0 ? Eigen::MatrixXd(Qt * (scale / qn)) : Qt;
  // Defective modes split by about √ε in the computed eigenvalues.
  const double tol = 1e-8 * scale;
  for (const Complex& mode : uncontrollable_modes(At.transpose(), weight)) {
    if (std::abs(std::abs(mode) - 1.0) > tol) continue;
    std::ostringstream msg;
    msg << "dare: the symplectic pencil has an eigenvalue on the unit circle ("
        << format_complex(mode) << "): "
        << (cross_term ? "a mode of A − B R⁻¹ Nᵀ on the unit circle is unobservable through "
                         "Q − N R⁻¹ Nᵀ"
                       : "a mode of A on the unit circle is unobservable through Q")
        << ", so no stabilizing solution exists. Make Q weight that mode (e.g. Q positive "
           "definite)";
    throw CareError(CareError::Kind::kImaginaryAxis, msg.str());
  }
}

}  // namespace

double dare_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& X, const Eigen::MatrixXd& N) {
  const Problem p = checked_problem(A, B, Q, R, N, "dare_residual");
  if (X.rows() != A.rows() || X.cols() != A.rows()) {
    throw InvalidArgument("dare_residual: X must be " + std::to_string(A.rows()) + "x" +
                          std::to_string(A.rows()) + ", got " + size_of(X));
  }
  if (!X.allFinite()) throw InvalidArgument("dare_residual: X has NaN or infinite entries");
  return evaluate(p, X).normalized;
}

DareSolution dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                  const Eigen::MatrixXd& R, const Eigen::MatrixXd& N) {
  const Problem p = checked_problem(A, B, Q, R, N, "dare");
  const detail::Cholesky rllt = cholesky_of_r(p.R);
  const Eigen::Index n = A.rows();

  // Without the cross term: X = Atᵀ X (I + G X)⁻¹ At + Qt, G = B R⁻¹ Bᵀ.
  const Eigen::MatrixXd r_inv_nt = rllt.solve(p.N.transpose());
  const Eigen::MatrixXd At = p.A - p.B * r_inv_nt;
  const Eigen::MatrixXd Qt = symmetric_part(p.Q - p.N * r_inv_nt);
  const Eigen::MatrixXd G = symmetric_part(p.B * rllt.solve(p.B.transpose()));

  int iterations = 0;
  const Doubling sda = doubling(At, G, Qt);
  iterations += sda.steps;
  if (sda.converged) {
    Eigen::MatrixXd X = sda.X;
    Evaluation ev = evaluate(p, X);
    iterations += refine(p, X, ev);
    if (std::optional<DareSolution> sol = accept(p, X, ev, iterations)) return *sol;
  }

  // Doubling fails (or finds a solution that does not stabilize) when (At, Qt) has an
  // undetectable mode outside the unit circle, as well as when no stabilizing solution exists.
  throw_if_unstabilizable(p.A, p.B);
  throw_if_on_unit_circle(At, Qt, N.size() != 0);
  // A stabilizing solution exists: start Hewer's iteration from the solution for Qt + δ I,
  // which is detectable and so solved by doubling.
  const double bn = p.B.squaredNorm();
  const double delta = std::max(Qt.norm(), bn > 0.0 ? p.R.norm() / bn : 1.0);
  const Doubling regularized =
      doubling(At, G, Qt + Eigen::MatrixXd::Identity(n, n) * (delta > 0.0 ? delta : 1.0));
  iterations += regularized.steps;
  double residual = std::numeric_limits<double>::infinity();
  if (regularized.converged) {
    Eigen::MatrixXd X = regularized.X;
    Evaluation ev = evaluate(p, X);
    if (const std::optional<int> steps = hewer(p, X, ev)) {
      iterations += *steps;
      iterations += refine(p, X, ev);
      if (std::optional<DareSolution> sol = accept(p, X, ev, iterations)) return *sol;
    }
    residual = ev.normalized;
  }
  throw CareError(CareError::Kind::kNotConverged,
                  "dare: no stabilizing solution found (doubling " +
                      std::string(sda.converged ? "converged" : "did not converge") + " in " +
                      std::to_string(sda.steps) + " steps, Newton stopped at residual " +
                      format_number(residual) +
                      "); the problem is too ill-conditioned. Check that Q weights every mode "
                      "of A near the unit circle and balance the units of the model");
}

}  // namespace smc::linalg
