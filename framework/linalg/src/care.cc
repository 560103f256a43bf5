#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/linalg/balance.h>
#include <smc/linalg/care.h>
#include <smc/linalg/ctrb.h>
#include <smc/linalg/lyap.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/schur.h>
#include <smc/linalg/schur_reorder.h>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "care_sda.h"
#include "factor.h"

namespace smc::linalg {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

void check_inputs(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                  const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows();
  const auto size = [](const Eigen::MatrixXd& M) {
    return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
  };
  if (A.cols() != n || n == 0) throw InvalidArgument("care: A must be square, got " + size(A));
  if (B.rows() != n || B.cols() == 0) {
    throw InvalidArgument("care: B must have " + std::to_string(n) + " rows, got " + size(B));
  }
  if (Q.rows() != n || Q.cols() != n) {
    throw InvalidArgument("care: Q must be " + std::to_string(n) + "x" + std::to_string(n) +
                          ", got " + size(Q));
  }
  const Eigen::Index m = B.cols();
  if (R.rows() != m || R.cols() != m) {
    throw InvalidArgument("care: R must be " + std::to_string(m) + "x" + std::to_string(m) +
                          ", got " + size(R));
  }
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite()) {
    throw InvalidArgument("care: A, B, Q or R has NaN or infinite entries");
  }
  if ((Q - Q.transpose()).norm() > 1e-12 * std::max(1.0, Q.norm())) {
    throw InvalidArgument("care: Q must be symmetric; use (Q + Qᵀ)/2");
  }
  if ((R - R.transpose()).norm() > 1e-12 * std::max(1.0, R.norm())) {
    throw InvalidArgument("care: R must be symmetric; use (R + Rᵀ)/2");
  }
}

Eigen::MatrixXd riccati_operator(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G,
                                 const Eigen::MatrixXd& Q, const Eigen::MatrixXd& X) {
  Eigen::MatrixXd res = A.transpose() * X + X * A - X * G * X + Q;
  return 0.5 * (res + res.transpose());
}

double normalized(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                  const Eigen::MatrixXd& X, const Eigen::MatrixXd& res) {
  const double xn = X.norm();
  const double denom = Q.norm() + 2.0 * A.norm() * xn + G.norm() * xn * xn;
  return denom > 0 ? res.norm() / denom : res.norm();
}

void throw_if_unstabilizable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

// R = L Lᵀ. @throws InvalidArgument, naming `caller`, unless R is positive definite.
detail::Cholesky cholesky_of_r(const Eigen::MatrixXd& R, const char* caller) {
  detail::Cholesky factor(R);
  if (!factor.positive_definite()) {
    throw InvalidArgument(std::string(caller) +
                          ": R must be positive definite; its smallest eigenvalue is " +
                          format_number(eigenvalues(R).real().minCoeff()));
  }
  return factor;
}
CareSolution solve_schur(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                         const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                         const detail::Cholesky& rllt, const CareOptions& options);
std::optional<CareSolution> solve_sda(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                      const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                                      const detail::Cholesky& rllt, const CareOptions& options);

}  // namespace

const char* care_method_name(CareMethod method) {
  switch (method) {
    case CareMethod::kAuto:
      return "auto";
    case CareMethod::kSda:
      return "sda";
    case CareMethod::kSchur:
      return "schur";
  }
  return "?";
}

double care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& X) {
  check_inputs(A, B, Q, R);
  if (X.rows() != A.rows() || X.cols() != A.rows()) {
    throw InvalidArgument("care_residual: X must be " + std::to_string(A.rows()) + "x" +
                          std::to_string(A.rows()) + ", got " + std::to_string(X.rows()) + "x" +
                          std::to_string(X.cols()));
  }
  const Eigen::MatrixXd G = B * cholesky_of_r(R, "care_residual").solve(B.transpose());
  return normalized(A, G, Q, X, riccati_operator(A, G, Q, X));
}

CareSolution care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                  const Eigen::MatrixXd& R, const CareOptions& options) {
  check_inputs(A, B, Q, R);
  const detail::Cholesky rllt = cholesky_of_r(R, "care");
  const Eigen::MatrixXd G = B * rllt.solve(B.transpose());
  if (options.method != CareMethod::kSchur && A.rows() <= detail::kSdaMaxOrder) {
    if (std::optional<CareSolution> fast = solve_sda(A, B, G, Q, rllt, options)) return *fast;
  }
  try {
    return solve_schur(A, B, G, Q, rllt, options);
  } catch (const CareError&) {
    // Tell an unstabilizable pair (the usual cause) apart from the other failures. The PBH test
    // costs as much as the solve itself, so it runs only when the solve fails.
    throw_if_unstabilizable(A, B);
    throw;
  }
}

namespace {

void throw_if_unstabilizable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  std::vector<std::complex<double>> unstable_unreachable;
  for (const auto& mode : uncontrollable_modes(A, B)) {
    if (mode.real() >= -1e-10 * std::max(1.0, A.norm())) unstable_unreachable.push_back(mode);
  }
  if (unstable_unreachable.empty()) return;
  std::ostringstream msg;
  msg << "care: (A, B) is not stabilizable: the mode(s)";
  for (const auto& mode : unstable_unreachable) msg << " " << format_complex(mode);
  msg << " are not in the open left half plane and cannot be moved by B; no stabilizing "
         "solution exists. Change the input matrix or the model";
  throw CareError(CareError::Kind::kUnstabilizable, msg.str());
}

void throw_if_on_axis(const Eigen::VectorXcd& eigenvalues, double axis_tol) {
  for (const std::complex<double>& lambda : eigenvalues) {
    if (std::abs(lambda.real()) <= axis_tol) {
      std::ostringstream msg;
      msg << "care: the Hamiltonian has an eigenvalue on the imaginary axis ("
          << format_complex(lambda)
          << "): a mode on the axis is unobservable through Q, so no stabilizing solution "
             "exists. Make Q weight that mode (e.g. Q positive definite)";
      throw CareError(CareError::Kind::kImaginaryAxis, msg.str());
    }
  }
}

void throw_unless_n_stable(Eigen::Index selected, Eigen::Index n) {
  if (selected != n) {
    throw CareError(CareError::Kind::kImaginaryAxis,
                    "care: the Hamiltonian has " + std::to_string(selected) +
                        " stable eigenvalues, expected " + std::to_string(n));
  }
}

// U21 U11⁻¹ (real part) from a basis [U11; U21] of the stable invariant subspace.
template <typename Matrix>
Eigen::MatrixXd graph_of(const Matrix& U11, const Matrix& U21, double& rcond) {
  const detail::Lu<typename Matrix::Scalar> lu(U11.transpose());
  rcond = lu.rcond();
  if (!(rcond > 1e3 * kEps)) {
    throw CareError(CareError::Kind::kSingularU11,
                    "care: the stable invariant subspace is not the graph of a matrix (U11 has "
                    "reciprocal condition " +
                        format_number(rcond) +
                        "); the problem is not stabilizable-detectable or is badly scaled");
  }
  return lu.solve(U21.transpose()).transpose().real();
}

// Laub's Schur method: the stable invariant subspace of H from a real Schur form ordered by
// block swaps in real arithmetic, X = U21 U11⁻¹. H is balanced first, Hb = D⁻¹ H D (exact,
// D = diag(D1, D2) of powers of 2): with [V11; V21] an orthonormal basis for Hb, [D1 V11; D2 V21]
// spans the subspace for H, so X = D2 (V21 V11⁻¹) D1⁻¹. On a badly scaled H (entries of very
// different sizes, as Hamiltonians of physical models have) this is much more accurate.
// `rcond` is that of U11.
Eigen::MatrixXd schur_solution(const Eigen::MatrixXd& H, Eigen::Index n, double& rcond) {
  const auto stable = [](std::complex<double> lambda) { return lambda.real() < 0.0; };
  Eigen::MatrixXd Hb = H;
  const Eigen::VectorXd d = balance(Hb);
  RealSchurForm schur = real_schur(Hb);
  throw_if_on_axis(schur_eigenvalues(schur.T), 1e3 * kEps * std::max(1.0, H.norm()));
  Eigen::MatrixXd Y;
  if (const std::optional<Eigen::Index> selected = reorder_real_schur(schur.T, schur.Q, stable)) {
    throw_unless_n_stable(*selected, n);
    Y = graph_of(Eigen::MatrixXd(schur.Q.topLeftCorner(n, n)),
                 Eigen::MatrixXd(schur.Q.bottomLeftCorner(n, n)), rcond);
  } else {
    // A block swap was rejected as ill-conditioned (not observed in practice): the complex
    // ordering by Givens swaps always proceeds, and the Newton steps below refine its result.
    const OrderedSchur complex = ordered_schur(Hb, stable);
    throw_unless_n_stable(complex.selected, n);
    Y = graph_of(Eigen::MatrixXcd(complex.U.topLeftCorner(n, n)),
                 Eigen::MatrixXcd(complex.U.bottomLeftCorner(n, n)), rcond);
  }
  const Eigen::MatrixXd X = d.tail(n).asDiagonal() * Y * d.head(n).cwiseInverse().asDiagonal();
  return 0.5 * (X + X.transpose());
}

// Newton-Kleinman refinement of X, then K and the closed-loop poles.
// @throws CareError kNotConverged when X does not stabilize A − B K.
CareSolution finish(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& G,
                    const Eigen::MatrixXd& Q, const detail::Cholesky& rllt, Eigen::MatrixXd X,
                    double r, Eigen::MatrixXd res, const CareOptions& options) {
  CareSolution sol;
  for (int step = 0; step < options.max_newton_steps && r > options.residual_tolerance; ++step) {
    // Newton-Kleinman: (A − G X)ᵀ ΔX + ΔX (A − G X) = −R(X).
    const Eigen::MatrixXd Ac = A - G * X;
    Eigen::MatrixXd dX;
    try {
      dX = lyap(Ac.transpose(), res);
    } catch (const DesignError&) {
      break;  // Closed loop too close to singular for a Newton step; keep the solution.
    }
    Eigen::MatrixXd candidate = X + dX;
    candidate = 0.5 * (candidate + candidate.transpose()).eval();
    const Eigen::MatrixXd cres = riccati_operator(A, G, Q, candidate);
    const double cr = normalized(A, G, Q, candidate, cres);
    if (!(cr < r)) break;
    X = candidate;
    res = cres;
    r = cr;
    ++sol.newton_steps;
  }

  sol.X = X;
  sol.K = rllt.solve(B.transpose() * X);
  sol.residual = r;
  const Eigen::MatrixXd closed = A - B * sol.K;
  sol.closed_loop_poles = sorted_by_real_part(eigenvalues(closed));
  if (sol.closed_loop_poles.real().maxCoeff() >= 0.0) {
    throw CareError(CareError::Kind::kNotConverged,
                    "care: the computed solution does not stabilize A − B K (residual " +
                        std::to_string(r) + "); the problem is too ill-conditioned");
  }
  return sol;
}

CareSolution solve_schur(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                         const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                         const detail::Cholesky& rllt, const CareOptions& options) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  double rcond = 0.0;
  const Eigen::MatrixXd X = schur_solution(H, n, rcond);
  Eigen::MatrixXd res = riccati_operator(A, G, Q, X);
  const double r = normalized(A, G, Q, X, res);
  CareSolution sol = finish(A, B, G, Q, rllt, X, r, std::move(res), options);
  sol.method = CareMethod::kSchur;
  sol.condition = 1.0 / rcond;
  return sol;
}

// The SDA solution when the method allows it (see care()): nothing when the Schur method must
// take over (no convergence, the condition estimate or residual too large for kAuto, or a
// result that does not stabilize).
std::optional<CareSolution> solve_sda(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                      const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                                      const detail::Cholesky& rllt, const CareOptions& options) {
  detail::SdaResult sda = detail::care_sda(A, G, Q);
  if (!sda.converged) return std::nullopt;
  Eigen::MatrixXd res = riccati_operator(A, G, Q, sda.X);
  const double r = normalized(A, G, Q, sda.X, res);
  if (!std::isfinite(r)) return std::nullopt;
  if (options.method == CareMethod::kAuto &&
      !(sda.condition <= options.sda_max_condition && r <= options.sda_max_residual)) {
    return std::nullopt;
  }
  try {
    CareSolution sol = finish(A, B, G, Q, rllt, std::move(sda.X), r, std::move(res), options);
    // kAuto: the closed loop must clear the imaginary axis by the margins the Schur path's
    // diagnosis uses (throw_if_on_axis, throw_if_unstabilizable), so that a problem it reports
    // as having no stabilizing solution is still reported so.
    const double h_norm = std::sqrt(2.0 * A.squaredNorm() + G.squaredNorm() + Q.squaredNorm());
    const double margin =
        std::max(1e3 * kEps * std::max(1.0, h_norm), 1e-10 * std::max(1.0, A.norm()));
    if (options.method == CareMethod::kAuto &&
        !(sol.closed_loop_poles.real().maxCoeff() < -margin)) {
      return std::nullopt;
    }
    sol.method = CareMethod::kSda;
    sol.condition = sda.condition;
    return sol;
  } catch (const CareError&) {
    return std::nullopt;  // Not stabilizing: the Schur method solves or diagnoses the problem.
  }
}

}  // namespace

}  // namespace smc::linalg
