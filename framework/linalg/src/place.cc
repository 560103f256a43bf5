#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/linalg/ctrb.h>
#include <smc/linalg/pinv.h>
#include <smc/linalg/place.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/schur.h>
#include <smc/linalg/svd.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "factor.h"

namespace smc::linalg {

namespace {

using Complex = std::complex<double>;
using Eigen::Index;

constexpr double kSameTol = 1e-10;  // Poles closer than this (relative) are equal or conjugate.
constexpr double kAccuracy = 1e-6;  // Largest accepted relative pole error.
constexpr Index kNone = -1;

double scale_of(Complex z) {
  return std::max(1.0, std::abs(z));
}
bool is_real(Complex z) {
  return z.imag() == 0.0;
}

std::string format(Complex z) {
  return format_complex(z);
}

template <typename Range>
std::string format_list(const Range& values) {
  return "[" + format_complex_list(values) + "]";
}

// Snaps nearly real poles to the real axis and makes every pair exactly conjugate.
Eigen::VectorXcd paired_poles(const Eigen::VectorXcd& poles) {
  const Index n = poles.size();
  Eigen::VectorXcd out = poles;
  for (Index i = 0; i < n; ++i) {
    if (std::abs(out(i).imag()) <= kSameTol * scale_of(out(i))) out(i) = out(i).real();
  }
  std::vector<bool> paired(static_cast<std::size_t>(n), false);
  for (Index i = 0; i < n; ++i) {
    if (out(i).imag() <= 0.0) continue;
    const Complex target = std::conj(out(i));
    Index best = kNone;
    for (Index j = 0; j < n; ++j) {
      if (out(j).imag() >= 0.0 || paired[static_cast<std::size_t>(j)]) continue;
      if (best == kNone || std::abs(out(j) - target) < std::abs(out(best) - target)) best = j;
    }
    if (best == kNone || std::abs(out(best) - target) > kSameTol * scale_of(target)) {
      throw InvalidArgument("place: pole " + format(out(i)) + " has no conjugate partner " +
                            format(target) + "; complex poles must come in conjugate pairs");
    }
    out(best) = target;
    paired[static_cast<std::size_t>(best)] = true;
  }
  for (Index j = 0; j < n; ++j) {
    if (out(j).imag() < 0.0 && !paired[static_cast<std::size_t>(j)]) {
      throw InvalidArgument("place: pole " + format(out(j)) + " has no conjugate partner " +
                            format(std::conj(out(j))) +
                            "; complex poles must come in conjugate pairs");
    }
  }
  return out;
}

void check_multiplicity(const Eigen::VectorXcd& poles, Index rank_b) {
  for (Index i = 0; i < poles.size(); ++i) {
    Index count = 0;
    for (Index j = 0; j < poles.size(); ++j) {
      if (std::abs(poles(j) - poles(i)) <= kSameTol * scale_of(poles(i))) ++count;
    }
    if (count > rank_b) {
      throw InvalidArgument("place: pole " + format(poles(i)) + " is requested " +
                            std::to_string(count) +
                            " times but rank(B) = " + std::to_string(rank_b) +
                            "; a pole may repeat at most rank(B) times, so spread the poles");
    }
  }
}

// Orthonormal basis of the null space of Mᴴ (M is n×k of full column rank): the last n − k
// columns of a complete QR of M.
template <typename Matrix>
Matrix null_of_adjoint(const Matrix& M) {
  const Index n = M.rows();
  if (M.cols() == 0) return Matrix::Identity(n, n);
  return detail::householder_qr<typename Matrix::Scalar>(M).Q.rightCols(n - M.cols());
}

// log |det X|, −∞ for a singular X.
double log_abs_det(const Eigen::MatrixXcd& X) {
  const double sum = detail::Lu<Complex>(X).log_abs_det();
  return std::isnan(sum) ? -std::numeric_limits<double>::infinity() : sum;
}

// Unit vector orthogonal to every column of X except column i.
Eigen::VectorXcd orthogonal_to_others(const Eigen::MatrixXcd& X, Index i) {
  const Index n = X.rows();
  Eigen::MatrixXcd others(n, n - 1);
  others << X.leftCols(i), X.rightCols(n - 1 - i);
  return detail::householder_qr<Complex>(others).Q.col(n - 1);
}

// The real unit x in span(S) (S real-valued, orthonormal) that maximizes |yᴴ x|.
Eigen::VectorXcd best_real_direction(const Eigen::MatrixXcd& S, const Eigen::VectorXcd& y) {
  const Eigen::VectorXcd g = S.adjoint() * y;
  Eigen::MatrixXd G(g.size(), 2);
  G << g.real(), g.imag();
  return S * svd(G).U.col(0).cast<Complex>();
}

// Deterministic, platform-independent uniform numbers in [−1, 1].
class Uniform {
 public:
  double operator()() {
    return 2.0 * static_cast<double>(gen_()) / static_cast<double>(std::mt19937::max()) - 1.0;
  }

 private:
  std::mt19937 gen_{20240607u};
};

// Pairs each requested pole with the nearest achieved one, closest pairs first (finite input).
Eigen::VectorXcd match(const Eigen::VectorXcd& requested, const Eigen::VectorXcd& achieved) {
  const Index n = requested.size();
  std::vector<bool> used_r(static_cast<std::size_t>(n), false);
  std::vector<bool> used_a(static_cast<std::size_t>(n), false);
  Eigen::VectorXcd out(n);
  for (Index step = 0; step < n; ++step) {
    Index bi = kNone;
    Index bj = kNone;
    double best = std::numeric_limits<double>::infinity();
    for (Index i = 0; i < n; ++i) {
      if (used_r[static_cast<std::size_t>(i)]) continue;
      for (Index j = 0; j < n; ++j) {
        if (used_a[static_cast<std::size_t>(j)]) continue;
        const double d = std::abs(requested(i) - achieved(j));
        if (d < best || bi == kNone) {
          best = d;
          bi = i;
          bj = j;
        }
      }
    }
    used_r[static_cast<std::size_t>(bi)] = used_a[static_cast<std::size_t>(bj)] = true;
    out(bi) = achieved(bj);
  }
  return out;
}

void check_inputs(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::VectorXcd& poles,
                  const PlaceOptions& options) {
  const Index n = A.rows();
  if (A.cols() != n) {
    throw InvalidArgument("place: A must be square, got " + std::to_string(A.rows()) + "x" +
                          std::to_string(A.cols()));
  }
  if (B.rows() != n) {
    throw InvalidArgument("place: B must have " + std::to_string(n) + " rows like A, got " +
                          std::to_string(B.rows()) + "x" + std::to_string(B.cols()));
  }
  if (poles.size() != n) {
    throw InvalidArgument("place: expected " + std::to_string(n) + " poles (one per state), got " +
                          std::to_string(poles.size()));
  }
  if (!A.allFinite() || !B.allFinite()) {
    throw InvalidArgument("place: A or B has NaN or infinite entries");
  }
  if (!poles.allFinite()) throw InvalidArgument("place: a requested pole is NaN or infinite");
  if (options.max_iterations < 0) {
    throw InvalidArgument("place: max_iterations must be >= 0, got " +
                          std::to_string(options.max_iterations));
  }
  if (!(options.rtol >= 0.0) || !std::isfinite(options.rtol)) {
    throw InvalidArgument("place: rtol must be finite and >= 0, got " +
                          format_number(options.rtol));
  }
}

}  // namespace

PlaceResult place(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::VectorXcd& poles,
                  const PlaceOptions& options) {
  check_inputs(A, B, poles, options);
  const Index n = A.rows();
  const Index m = B.cols();
  PlaceResult result;
  result.requested_poles = sorted_by_real_part(paired_poles(poles));
  const Eigen::VectorXcd& lambda = result.requested_poles;
  if (n == 0) {
    result.K = Eigen::MatrixXd::Zero(m, 0);
    result.achieved_poles = lambda;
    result.eigenvector_condition = 1.0;
    return result;
  }

  const std::vector<Complex> stuck = uncontrollable_modes(A, B);
  if (!stuck.empty()) {
    throw DesignError("place: (A, B) is not controllable: the modes " + format_list(stuck) +
                      " of A stay fixed under any feedback; give B a component that reaches "
                      "them or remove them from the model");
  }

  // Work with a full-column-rank B_r: B = U_r Σ_r V_rᵀ, B_r = U_r Σ_r, K = V_r K_r.
  const Index r = rank(B);
  check_multiplicity(lambda, r);
  Eigen::MatrixXd Br = B;
  Eigen::MatrixXd Vr;
  if (r < m) {
    const Svd d = svd(B);
    Br = d.U.leftCols(r) * d.S.head(r).asDiagonal();
    Vr = d.V.leftCols(r);
  }

  // B_r = [U0 U1] [Z; 0].
  const detail::Qr<double> qr = detail::householder_qr<double>(Br);
  const Eigen::MatrixXd U0 = qr.Q.leftCols(r);
  const Eigen::MatrixXd U1 = qr.Q.rightCols(n - r);
  const Eigen::MatrixXd Z = qr.R.topRows(r);

  // partner[i]: index of the conjugate of a complex pole; free: the poles whose eigenvector is
  // chosen (real ones and the upper member of each pair).
  std::vector<Index> partner(static_cast<std::size_t>(n), kNone);
  std::vector<Index> free;
  for (Index i = 0; i < n; ++i) {
    if (is_real(lambda(i))) {
      free.push_back(i);
    } else if (lambda(i).imag() > 0.0) {
      free.push_back(i);
      for (Index j = 0; j < n; ++j) {
        if (lambda(j) == std::conj(lambda(i)) && partner[static_cast<std::size_t>(j)] == kNone) {
          partner[static_cast<std::size_t>(i)] = j;
          partner[static_cast<std::size_t>(j)] = i;
          break;
        }
      }
    }
  }

  // S_i: orthonormal basis of the admissible eigenvectors, null(U1ᵀ (A − λ_i I)); real for a
  // real pole, conjugate for the conjugate pole.
  std::vector<Eigen::MatrixXcd> S(static_cast<std::size_t>(n));
  for (const Index i : free) {
    if (is_real(lambda(i))) {
      Eigen::MatrixXd shifted = A;
      shifted.diagonal().array() -= lambda(i).real();
      S[static_cast<std::size_t>(i)] =
          null_of_adjoint<Eigen::MatrixXd>(shifted.transpose() * U1).cast<Complex>();
    } else {
      Eigen::MatrixXcd shifted = A.cast<Complex>();
      shifted.diagonal().array() -= lambda(i);
      S[static_cast<std::size_t>(i)] =
          null_of_adjoint<Eigen::MatrixXcd>(shifted.adjoint() * U1.cast<Complex>());
    }
  }

  // Initial eigenvectors: projections of fixed pseudo-random vectors (independent also for
  // repeated poles, which share S_i).
  Eigen::MatrixXcd X(n, n);
  Uniform uniform;
  const auto set_column = [&](Index i, const Eigen::VectorXcd& x) {
    X.col(i) = x.normalized();
    const Index p = partner[static_cast<std::size_t>(i)];
    if (p != kNone) X.col(p) = X.col(i).conjugate();
  };
  for (const Index i : free) {
    const Eigen::MatrixXcd& Si = S[static_cast<std::size_t>(i)];
    Eigen::VectorXcd v(n);
    for (Index k = 0; k < n; ++k) {
      v(k) = is_real(lambda(i)) ? Complex(uniform(), 0.0) : Complex(uniform(), uniform());
    }
    Eigen::VectorXcd x = Si * (Si.adjoint() * v);
    if (x.norm() <= 1e-8 * v.norm()) x = Si.col(0);
    set_column(i, x);
  }

  // KNV method 0: each x_i in turn maximizes |det X| with the other columns fixed; a pair
  // moves together. No freedom for a single input. The direction orthogonal to the other
  // columns is X⁻ᴴ e_i; X⁻¹ is refactored every sweep and kept by rank-one updates within it.
  double log_det = log_abs_det(X);
  Eigen::MatrixXcd best_X = X;
  double best_log_det = log_det;
  if (r >= 2) {
    for (int sweep = 1; sweep <= options.max_iterations; ++sweep) {
      bool have_inverse = std::isfinite(log_det);
      Eigen::MatrixXcd Xinv;
      if (have_inverse) Xinv = detail::Lu<Complex>(X).inverse();
      const auto replace_column = [&](Index j, const Eigen::VectorXcd& x) {
        if (have_inverse) {
          // Sherman-Morrison for X + (x − x_j) e_jᵀ; the denominator is det X' / det X.
          const Eigen::VectorXcd w = Xinv * (x - X.col(j));
          const Complex denominator = 1.0 + w(j);
          if (std::abs(denominator) > 1e-8) {
            Xinv -= (w / denominator) * Xinv.row(j);
          } else {
            have_inverse = false;
          }
        }
        X.col(j) = x;
      };
      for (const Index i : free) {
        const Eigen::MatrixXcd& Si = S[static_cast<std::size_t>(i)];
        const Eigen::VectorXcd y =
            have_inverse ? Eigen::VectorXcd(Xinv.row(i).adjoint()) : orthogonal_to_others(X, i);
        Eigen::VectorXcd x = is_real(lambda(i)) ? best_real_direction(Si, y)
                                                : Eigen::VectorXcd(Si * (Si.adjoint() * y));
        if (!(x.norm() > 1e-12 * y.norm())) continue;
        x.normalize();
        replace_column(i, x);
        const Index p = partner[static_cast<std::size_t>(i)];
        if (p != kNone) replace_column(p, x.conjugate());
      }
      result.iterations = sweep;
      const double new_log_det = log_abs_det(X);
      if (new_log_det > best_log_det) {
        best_log_det = new_log_det;
        best_X = X;
      }
      const double change = std::isfinite(log_det) && std::isfinite(new_log_det)
                                ? std::abs(std::expm1(new_log_det - log_det))
                                : std::numeric_limits<double>::infinity();
      log_det = new_log_det;
      if (change < options.rtol) break;
    }
    X = best_X;
  }

  const Eigen::VectorXd sv = singular_values(X);
  result.eigenvector_condition = sv(0) / sv(n - 1);
  if (!(sv(n - 1) > 0.0) || !std::isfinite(result.eigenvector_condition)) {
    throw DesignError("place: no independent closed-loop eigenvectors exist for the poles " +
                      format_list(lambda) + "; spread repeated or clustered poles apart");
  }

  // Closed loop M = X Λ X⁻¹ (real up to roundoff), then B_r K_r = A − M.
  const detail::Lu<Complex> lu(X.transpose());
  const Eigen::MatrixXcd XL = X * lambda.asDiagonal();
  const Eigen::MatrixXd M = lu.solve(XL.transpose()).transpose().real();
  const Eigen::MatrixXd Kr = Z.triangularView<Eigen::Upper>().solve(U0.transpose() * (A - M));
  result.K = r < m ? Eigen::MatrixXd(Vr * Kr) : Kr;

  // Verify on the actual closed loop.
  const Eigen::MatrixXd closed = A - B * result.K;
  result.max_pole_error = std::numeric_limits<double>::infinity();
  result.achieved_poles = Eigen::VectorXcd::Constant(n, std::numeric_limits<double>::quiet_NaN());
  if (closed.allFinite()) {
    Eigen::VectorXcd achieved;
    try {
      achieved = linalg::eigenvalues(closed);
    } catch (const InvalidArgument&) {  // The QR iteration did not converge: NaN poles.
    }
    if (achieved.size() == n && achieved.allFinite()) {
      result.achieved_poles = match(lambda, achieved);
      result.max_pole_error = 0.0;
      for (Index i = 0; i < n; ++i) {
        result.max_pole_error =
            std::max(result.max_pole_error,
                     std::abs(result.achieved_poles(i) - lambda(i)) / scale_of(lambda(i)));
      }
    }
  }
  if (!(result.max_pole_error <= kAccuracy)) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "place: the poles could not be placed accurately: requested " << format_list(lambda)
        << ", achieved " << format_list(result.achieved_poles) << " (max relative error "
        << result.max_pole_error << " > " << kAccuracy << ", eigenvector condition "
        << result.eigenvector_condition
        << "); move clustered poles apart or request poles closer to those of A";
    throw DesignError(msg.str());
  }
  return result;
}

}  // namespace smc::linalg
