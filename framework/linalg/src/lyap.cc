#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/linalg/lyap.h>
#include <smc/linalg/schur.h>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

namespace smc::linalg {

namespace {

using Complex = std::complex<double>;

void check_square(const Eigen::MatrixXd& M, const char* name, const char* who) {
  if (M.rows() != M.cols()) {
    throw InvalidArgument(std::string(who) + ": " + name + " must be square, got " +
                          std::to_string(M.rows()) + "x" + std::to_string(M.cols()));
  }
  if (!M.allFinite()) {
    throw InvalidArgument(std::string(who) + ": " + name + " has NaN or infinite entries");
  }
}

// The complex Schur form from smc's own real Schur form (schur.h): Eigen's ComplexSchur would
// be one more costly template to compile, and a slower iteration.
OrderedSchur complex_schur(const Eigen::MatrixXd& M) {
  return ordered_schur(M, [](Complex) { return false; });
}

// Bartels-Stewart: A = U S Uᴴ, B = V R Vᴴ, then S Y + Y R = Uᴴ C V column by column.
Eigen::MatrixXd solve_sylvester(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::MatrixXd& C, const char* who) {
  const Eigen::Index n = A.rows();
  const Eigen::Index p = B.rows();
  if (n == 0 || p == 0) return Eigen::MatrixXd::Zero(n, p);
  const OrderedSchur sa = complex_schur(A);
  const OrderedSchur sb = complex_schur(B);
  const Eigen::MatrixXcd& S = sa.S;
  const Eigen::MatrixXcd& R = sb.S;
  const Eigen::MatrixXcd F = sa.U.adjoint() * C.cast<Complex>() * sb.U;
  const double scale = std::max(S.cwiseAbs().maxCoeff(), R.cwiseAbs().maxCoeff());
  const double tiny = std::max(scale, 1.0) * 1e3 * std::numeric_limits<double>::epsilon();
  Eigen::MatrixXcd Y(n, p);
  Eigen::MatrixXcd shifted = S;
  for (Eigen::Index k = 0; k < p; ++k) {
    Eigen::VectorXcd rhs = F.col(k);
    if (k > 0) rhs.noalias() -= Y.leftCols(k) * R.col(k).head(k);
    shifted.diagonal() = S.diagonal().array() + R(k, k);
    if (shifted.diagonal().cwiseAbs().minCoeff() <= tiny) {
      std::ostringstream msg;
      msg << who << ": the equation is singular (eigenvalues λ of the left and μ of the right "
          << "matrix with λ + μ = 0, e.g. μ = " << format_complex(R(k, k))
          << "); no unique solution exists. For lyap, A must have no eigenvalue pair summing to "
             "zero (a Hurwitz A is always fine)";
      throw DesignError(msg.str());
    }
    Y.col(k) = shifted.triangularView<Eigen::Upper>().solve(rhs);
  }
  return (sa.U * Y * sb.U.adjoint()).real();
}

// Lyapunov by Bartels-Stewart on one Schur form: A real, so Aᵀ = Aᴴ = U Sᴴ Uᴴ, and
// A X + X Aᵀ = C becomes S Y + Y Sᴴ = Uᴴ C U with Y = Uᴴ X U. Column k of Y Sᴴ involves the
// columns j ≥ k of Y (Sᴴ is lower triangular), so the columns are solved last to first.
Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C) {
  const Eigen::Index n = A.rows();
  if (n == 0) return Eigen::MatrixXd::Zero(0, 0);
  const OrderedSchur sa = complex_schur(A);
  const Eigen::MatrixXcd& S = sa.S;
  const Eigen::MatrixXcd& U = sa.U;
  const Eigen::MatrixXcd F = U.adjoint() * C.cast<Complex>() * U;
  const double scale = S.cwiseAbs().maxCoeff();
  const double tiny = std::max(scale, 1.0) * 1e3 * std::numeric_limits<double>::epsilon();
  Eigen::MatrixXcd Y(n, n);
  Eigen::MatrixXcd shifted = S;
  for (Eigen::Index k = n - 1; k >= 0; --k) {
    Eigen::VectorXcd rhs = F.col(k);
    const Eigen::Index later = n - 1 - k;
    if (later > 0) rhs.noalias() -= Y.rightCols(later) * S.row(k).tail(later).adjoint();
    const Complex mu = std::conj(S(k, k));  // an eigenvalue of Aᵀ
    shifted.diagonal() = S.diagonal().array() + mu;
    if (shifted.diagonal().cwiseAbs().minCoeff() <= tiny) {
      std::ostringstream msg;
      msg << "lyap: the equation is singular (eigenvalues λ of the left and μ of the right "
          << "matrix with λ + μ = 0, e.g. μ = " << format_complex(mu)
          << "); no unique solution exists. For lyap, A must have no eigenvalue pair summing to "
             "zero (a Hurwitz A is always fine)";
      throw DesignError(msg.str());
    }
    Y.col(k) = shifted.triangularView<Eigen::Upper>().solve(rhs);
  }
  return (U * Y * U.adjoint()).real();
}

}  // namespace

Eigen::MatrixXd sylvester(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                          const Eigen::MatrixXd& C) {
  check_square(A, "A", "sylvester");
  check_square(B, "B", "sylvester");
  if (C.rows() != A.rows() || C.cols() != B.rows() || !C.allFinite()) {
    throw InvalidArgument("sylvester: C must be finite and " + std::to_string(A.rows()) + "x" +
                          std::to_string(B.rows()));
  }
  return solve_sylvester(A, B, C, "sylvester");
}

Eigen::MatrixXd lyap(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  check_square(A, "A", "lyap");
  check_square(Q, "Q", "lyap");
  if (Q.rows() != A.rows()) {
    throw InvalidArgument("lyap: Q must be " + std::to_string(A.rows()) + "x" +
                          std::to_string(A.rows()) + " like A, got " + std::to_string(Q.rows()) +
                          "x" + std::to_string(Q.cols()));
  }
  Eigen::MatrixXd X = solve_lyapunov(A, -Q);
  if ((Q - Q.transpose()).norm() <= 1e-14 * std::max(1.0, Q.norm())) {
    X = 0.5 * (X + X.transpose()).eval();
  }
  return X;
}

double lyap_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& X) {
  check_square(A, "A", "lyap_residual");
  for (const auto& [M, name] : {std::pair{&Q, "Q"}, std::pair{&X, "X"}}) {
    if (M->rows() != A.rows() || M->cols() != A.rows()) {
      throw InvalidArgument("lyap_residual: " + std::string(name) + " must be " +
                            std::to_string(A.rows()) + "x" + std::to_string(A.rows()) + ", like A");
    }
  }
  const double denom = 2.0 * A.norm() * X.norm() + Q.norm();
  const double num = (A * X + X * A.transpose() + Q).norm();
  return denom > 0 ? num / denom : num;
}

}  // namespace smc::linalg
