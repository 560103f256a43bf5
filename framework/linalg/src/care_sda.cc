#include "care_sda.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace smc::linalg::detail {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Compiled for each n ≤ kSdaMaxOrder: fixed-size products are unrolled and need no heap.
template <int N>
using Mat = Eigen::Matrix<double, N, N>;
template <int N>
using RowMat = Eigen::Matrix<double, N, N, Eigen::RowMajor>;

template <typename M>
double norm1(const M& m) {
  return m.cwiseAbs().colwise().sum().maxCoeff();
}

// inv = M⁻¹ by Gauss-Jordan with partial pivoting (row operations on row-major copies);
// returns 1/(‖M‖₁‖M⁻¹‖₁), 0 when M is singular or not finite.
template <int N>
double invert(const Mat<N>& M, Mat<N>& inv) {
  RowMat<N> a = M;
  RowMat<N> b = RowMat<N>::Identity();
  for (int k = 0; k < N; ++k) {
    int p = k;
    double best = std::abs(a(k, k));
    for (int i = k + 1; i < N; ++i) {
      if (std::abs(a(i, k)) > best) {
        best = std::abs(a(i, k));
        p = i;
      }
    }
    if (!(best > 0.0) || !std::isfinite(best)) return 0.0;
    if (p != k) {
      a.row(p).swap(a.row(k));
      b.row(p).swap(b.row(k));
    }
    const double s = 1.0 / a(k, k);
    a.row(k) *= s;
    b.row(k) *= s;
    for (int i = 0; i < N; ++i) {
      const double f = a(i, k);
      if (i == k || f == 0.0) continue;
      a.row(i) -= f * a.row(k);
      b.row(i) -= f * b.row(k);
    }
  }
  inv = b;
  const double r = 1.0 / (norm1(M) * norm1(inv));
  return std::isfinite(r) ? r : 0.0;
}

// The geometric mean of |λ| over the eigenvalues of H = [A −G; −Q −Aᵀ], |det H|^(1/2n) (by LU
// with partial pivoting, in logarithms); 0 when H is singular or not finite.
template <int N>
double eigenvalue_scale(const Mat<N>& A, const Mat<N>& G, const Mat<N>& Q) {
  RowMat<2 * N> h;
  h << A, -G, -Q, -A.transpose();
  double log_det = 0.0;
  for (int k = 0; k < 2 * N; ++k) {
    int p = k;
    double best = std::abs(h(k, k));
    for (int i = k + 1; i < 2 * N; ++i) {
      if (std::abs(h(i, k)) > best) {
        best = std::abs(h(i, k));
        p = i;
      }
    }
    if (!(best > 0.0) || !std::isfinite(best)) return 0.0;
    if (p != k) h.row(p).swap(h.row(k));
    log_det += std::log(best);
    for (int i = k + 1; i < 2 * N; ++i) {
      const double f = h(i, k) / h(k, k);
      if (f != 0.0) h.row(i).tail(2 * N - k) -= f * h.row(k).tail(2 * N - k);
    }
  }
  return std::exp(log_det / (2.0 * N));
}

// Symplectic diagonal scaling: s (powers of 2) with A ← S⁻¹ A S, G ← S⁻¹ G S⁻¹, Q ← S Q S, so
// that for each state the 1-norms of what grows with s_i (column i of A, row i of Q) and of
// what shrinks (row i of A and of G) are about equal. It maps X to S X S, and the Hamiltonian
// to a similar one, diag(S, S⁻¹)⁻¹ H diag(S, S⁻¹).
template <int N>
Eigen::Array<double, N, 1> scale_symplectic(Mat<N>& A, Mat<N>& G, Mat<N>& Q) {
  Eigen::Array<double, N, 1> s = Eigen::Array<double, N, 1>::Ones();
  for (int sweep = 0; sweep < 8; ++sweep) {
    bool changed = false;
    for (int i = 0; i < N; ++i) {
      const double grows =
          A.col(i).cwiseAbs().sum() - std::abs(A(i, i)) + Q.row(i).cwiseAbs().sum();
      const double shrinks =
          A.row(i).cwiseAbs().sum() - std::abs(A(i, i)) + G.row(i).cwiseAbs().sum();
      if (!(grows > 0.0) || !(shrinks > 0.0)) continue;
      const double f = std::exp2(std::round(0.5 * std::log2(shrinks / grows)));
      if (f == 1.0 || !std::isfinite(f)) continue;
      // f·grows + shrinks/f < 0.95 (grows + shrinks): the balance improves enough.
      if (!(f * grows + shrinks / f < 0.95 * (grows + shrinks))) continue;
      changed = true;
      s(i) *= f;
      A.col(i) *= f;
      A.row(i) /= f;
      G.row(i) /= f;
      G.col(i) /= f;
      Q.row(i) *= f;
      Q.col(i) *= f;
    }
    if (!changed) break;
  }
  return s;
}

template <int N>
void symmetrize(Mat<N>& M) {
  M = 0.5 * (M + M.transpose()).eval();
}

template <int N>
SdaResult run(const Eigen::MatrixXd& A_in, const Eigen::MatrixXd& G_in, const Eigen::MatrixXd& Q_in,
              int max_iterations) {
  SdaResult out;
  Mat<N> A = A_in, G = G_in, Q = Q_in;
  const Eigen::Array<double, N, 1> s = scale_symplectic<N>(A, G, Q);
  const Mat<N> I = Mat<N>::Identity();
  double min_rcond = 1.0;

  // γ: the geometric mean of the Hamiltonian's |λ| (each stable λ then maps into the unit disk
  // about as far from its edge as the others), else a norm bound; doubled while A − γI is nearly
  // singular.
  double gamma = eigenvalue_scale<N>(A, G, Q);
  if (!(gamma > 0.0) || !std::isfinite(gamma)) {
    gamma = std::sqrt((A.squaredNorm() + G.norm() * Q.norm()) / N);
  }
  if (!(gamma > 0.0) || !std::isfinite(gamma)) gamma = 1.0;
  Mat<N> Ag_inv;
  double r = 0.0;
  for (int attempt = 0; attempt < 4; ++attempt, gamma *= 2.0) {
    r = invert<N>(A - gamma * I, Ag_inv);
    if (r > 1e-8) break;
  }
  if (r == 0.0) return out;
  min_rcond = std::min(min_rcond, r);
  out.gamma = gamma;

  // W_γ = A_γᵀ + Q A_γ⁻¹ G; E_0 = I + 2γ W_γ⁻ᵀ, G_0 = 2γ A_γ⁻¹ G W_γ⁻¹, H_0 = 2γ W_γ⁻¹ Q A_γ⁻¹.
  Mat<N> W_inv;
  r = invert<N>((A - gamma * I).transpose() + Q * Ag_inv * G, W_inv);
  if (r == 0.0) return out;
  min_rcond = std::min(min_rcond, r);
  Mat<N> E = I + 2.0 * gamma * W_inv.transpose();
  Mat<N> Gk = 2.0 * gamma * Ag_inv * G * W_inv;
  Mat<N> Hk = 2.0 * gamma * W_inv * Q * Ag_inv;
  symmetrize<N>(Gk);
  symmetrize<N>(Hk);

  Mat<N> Winv, Z1, Z2, dH;
  for (int k = 0; k < max_iterations; ++k) {
    r = invert<N>(I + Gk * Hk, Winv);
    min_rcond = std::min(min_rcond, r);
    if (r == 0.0) break;
    Z1.noalias() = Winv * E;
    Z2.noalias() = Winv * Gk;
    // H ← H + Eᵀ H W⁻¹ E, G ← G + E W⁻¹ G Eᵀ, E ← E W⁻¹ E.
    dH.noalias() = E.transpose() * (Hk * Z1);
    Gk.noalias() += (E * Z2) * E.transpose();
    E = (E * Z1).eval();
    symmetrize<N>(dH);
    Hk += dH;
    symmetrize<N>(Gk);
    ++out.iterations;
    if (!Hk.allFinite()) break;
    if (norm1(dH) <= kEps * norm1(Hk)) {
      out.converged = true;
      break;
    }
  }
  out.condition = 1.0 / min_rcond;
  // X = S⁻¹ X̃ S⁻¹.
  const Eigen::Array<double, N, 1> s_inv = s.inverse();
  out.X = s_inv.matrix().asDiagonal() * Hk * s_inv.matrix().asDiagonal();
  return out;
}

template <int... Ns>
SdaResult dispatch(std::integer_sequence<int, Ns...>, const Eigen::MatrixXd& A,
                   const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q, int max_iterations) {
  SdaResult out;
  const int n = static_cast<int>(A.rows());
  (void)((n == Ns + 1 ? (out = run<Ns + 1>(A, G, Q, max_iterations), true) : false) || ...);
  return out;
}

}  // namespace

SdaResult care_sda(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                   int max_iterations) {
  return dispatch(std::make_integer_sequence<int, kSdaMaxOrder>(), A, G, Q, max_iterations);
}

}  // namespace smc::linalg::detail
