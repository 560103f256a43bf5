#include "care_sda.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace smc::linalg::detail {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Storage of fixed maximum size: no heap, and one instantiation for every n ≤ kSdaMaxOrder (a
// copy per n, with its products unrolled, made the CARE of example 2 about a fifth faster and
// cost 70 s of compile time).
constexpr int kMax = static_cast<int>(kSdaMaxOrder);
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
using RowMat2 =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, 2 * kMax, 2 * kMax>;
using Vec = Eigen::Array<double, Eigen::Dynamic, 1, 0, kMax, 1>;

template <typename M>
double norm1(const M& m) {
  return m.cwiseAbs().colwise().sum().maxCoeff();
}

// inv = M⁻¹ by Gauss-Jordan with partial pivoting (row operations on row-major copies);
// returns 1/(‖M‖₁‖M⁻¹‖₁), 0 when M is singular or not finite.
double invert(const Mat& M, Mat& inv) {
  const int n = static_cast<int>(M.rows());
  // Row-major working copies; the columns of `a` left of the pivot are never read again, so
  // only those right of it are updated.
  double a[kMax][kMax], b[kMax][kMax];
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      a[i][j] = M(i, j);
      b[i][j] = i == j ? 1.0 : 0.0;
    }
  }
  for (int k = 0; k < n; ++k) {
    int p = k;
    double best = std::abs(a[k][k]);
    for (int i = k + 1; i < n; ++i) {
      if (std::abs(a[i][k]) > best) {
        best = std::abs(a[i][k]);
        p = i;
      }
    }
    if (!(best > 0.0) || !std::isfinite(best)) return 0.0;
    if (p != k) {
      std::swap_ranges(a[p] + k, a[p] + n, a[k] + k);
      std::swap_ranges(b[p], b[p] + n, b[k]);
    }
    const double s = 1.0 / a[k][k];
    for (int j = k + 1; j < n; ++j) a[k][j] *= s;
    for (int j = 0; j < n; ++j) b[k][j] *= s;
    for (int i = 0; i < n; ++i) {
      const double f = a[i][k];
      if (i == k || f == 0.0) continue;
      for (int j = k + 1; j < n; ++j) a[i][j] -= f * a[k][j];
      for (int j = 0; j < n; ++j) b[i][j] -= f * b[k][j];
    }
  }
  inv.resize(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) inv(i, j) = b[i][j];
  }
  const double r = 1.0 / (norm1(M) * norm1(inv));
  return std::isfinite(r) ? r : 0.0;
}

// The geometric mean of |λ| over the eigenvalues of H = [A −G; −Q −Aᵀ], |det H|^(1/2n) (by LU
// with partial pivoting, in logarithms); 0 when H is singular or not finite.
double eigenvalue_scale(const Mat& A, const Mat& G, const Mat& Q) {
  const int N = static_cast<int>(A.rows());
  RowMat2 h(2 * N, 2 * N);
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
Vec scale_symplectic(Mat& A, Mat& G, Mat& Q) {
  const int N = static_cast<int>(A.rows());
  Vec s = Vec::Ones(N);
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

void symmetrize(Mat& M) {
  M = 0.5 * (M + M.transpose()).eval();
}

SdaResult run(const Eigen::MatrixXd& A_in, const Eigen::MatrixXd& G_in, const Eigen::MatrixXd& Q_in,
              int max_iterations) {
  SdaResult out;
  const int N = static_cast<int>(A_in.rows());
  Mat A = A_in, G = G_in, Q = Q_in;
  const Vec s = scale_symplectic(A, G, Q);
  const Mat I = Mat::Identity(N, N);
  double min_rcond = 1.0;

  // γ: the geometric mean of the Hamiltonian's |λ| (each stable λ then maps into the unit disk
  // about as far from its edge as the others), else a norm bound; doubled while A − γI is nearly
  // singular.
  double gamma = eigenvalue_scale(A, G, Q);
  if (!(gamma > 0.0) || !std::isfinite(gamma)) {
    gamma = std::sqrt((A.squaredNorm() + G.norm() * Q.norm()) / N);
  }
  if (!(gamma > 0.0) || !std::isfinite(gamma)) gamma = 1.0;
  Mat Ag_inv;
  double r = 0.0;
  for (int attempt = 0; attempt < 4; ++attempt, gamma *= 2.0) {
    r = invert(A - gamma * I, Ag_inv);
    if (r > 1e-8) break;
  }
  if (r == 0.0) return out;
  min_rcond = std::min(min_rcond, r);
  out.gamma = gamma;

  // W_γ = A_γᵀ + Q A_γ⁻¹ G; E_0 = I + 2γ W_γ⁻ᵀ, G_0 = 2γ A_γ⁻¹ G W_γ⁻¹, H_0 = 2γ W_γ⁻¹ Q A_γ⁻¹.
  Mat W_inv;
  r = invert((A - gamma * I).transpose() + Q * Ag_inv * G, W_inv);
  if (r == 0.0) return out;
  min_rcond = std::min(min_rcond, r);
  Mat E = I + 2.0 * gamma * W_inv.transpose();
  Mat Gk = 2.0 * gamma * Ag_inv * G * W_inv;
  Mat Hk = 2.0 * gamma * W_inv * Q * Ag_inv;
  symmetrize(Gk);
  symmetrize(Hk);

  // The products are lazy (coefficient by coefficient): at these sizes Eigen's blocked product
  // costs more in its set-up than it saves.
  Mat Winv, Z1, Z2, T, dH;
  for (int k = 0; k < max_iterations; ++k) {
    r = invert(I + Gk.lazyProduct(Hk), Winv);
    min_rcond = std::min(min_rcond, r);
    if (r == 0.0) break;
    Z1.noalias() = Winv.lazyProduct(E);
    Z2.noalias() = Winv.lazyProduct(Gk);
    // H ← H + Eᵀ H W⁻¹ E, G ← G + E W⁻¹ G Eᵀ, E ← E W⁻¹ E.
    T.noalias() = Hk.lazyProduct(Z1);
    dH.noalias() = E.transpose().lazyProduct(T);
    T.noalias() = E.lazyProduct(Z2);
    Gk.noalias() += T.lazyProduct(E.transpose());
    T.noalias() = E.lazyProduct(Z1);
    E = T;
    symmetrize(dH);
    Hk += dH;
    symmetrize(Gk);
    ++out.iterations;
    if (!Hk.allFinite()) break;
    if (norm1(dH) <= kEps * norm1(Hk)) {
      out.converged = true;
      break;
    }
  }
  out.condition = 1.0 / min_rcond;
  // X = S⁻¹ X̃ S⁻¹.
  const Vec s_inv = s.inverse();
  out.X = s_inv.matrix().asDiagonal() * Hk * s_inv.matrix().asDiagonal();
  return out;
}

}  // namespace

SdaResult care_sda(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                   int max_iterations) {
  if (A.rows() < 1 || A.rows() > kSdaMaxOrder) return {};
  return run(A, G, Q, max_iterations);
}

}  // namespace smc::linalg::detail
