#include "care_sda.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace smc::linalg::detail {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kSdaMaxOrder, kSdaMaxOrder>;

double norm1(const Small& M) {
  return M.cwiseAbs().colwise().sum().maxCoeff();
}

// inv = M⁻¹ by Gauss-Jordan with partial pivoting; returns 1/(‖M‖₁‖M⁻¹‖₁), 0 when singular.
double invert(const Small& M, Small& inv) {
  const Eigen::Index n = M.rows();
  Small a = M;
  inv.setIdentity(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index p = k;
    a.col(k).tail(n - k).cwiseAbs().maxCoeff(&p);
    p += k;
    const double pivot = a(p, k);
    if (pivot == 0.0 || !std::isfinite(pivot)) return 0.0;
    if (p != k) {
      a.row(p).swap(a.row(k));
      inv.row(p).swap(inv.row(k));
    }
    const double s = 1.0 / pivot;
    a.row(k) *= s;
    inv.row(k) *= s;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double f = a(i, k);
      if (i == k || f == 0.0) continue;
      a.row(i).tail(n - k) -= f * a.row(k).tail(n - k);
      inv.row(i) -= f * inv.row(k);
    }
  }
  const double r = 1.0 / (norm1(M) * norm1(inv));
  return std::isfinite(r) ? r : 0.0;
}

void symmetrize(Small& M) {
  M = 0.5 * (M + M.transpose()).eval();
}

}  // namespace

SdaResult care_sda(const Eigen::MatrixXd& A_in, const Eigen::MatrixXd& G_in,
                   const Eigen::MatrixXd& Q_in, int max_iterations) {
  SdaResult out;
  const Eigen::Index n = A_in.rows();
  if (n == 0 || n > kSdaMaxOrder) return out;
  const Small A = A_in, G = G_in, Q = Q_in;
  const Small I = Small::Identity(n, n);
  double min_rcond = 1.0;
  const auto track = [&](double r) { min_rcond = std::min(min_rcond, r); };

  // γ about the size of the Hamiltonian's eigenvalues: √((‖A‖² + ‖G‖‖Q‖)/n), Frobenius norms.
  double gamma = std::sqrt((A.squaredNorm() + G.norm() * Q.norm()) / static_cast<double>(n));
  if (!(gamma > 0.0) || !std::isfinite(gamma)) gamma = 1.0;
  Small Ag_inv(n, n);
  double r = 0.0;
  for (int attempt = 0; attempt < 4; ++attempt, gamma *= 2.0) {
    r = invert(A - gamma * I, Ag_inv);
    if (r > 1e-8) break;
  }
  if (r == 0.0) return out;
  track(r);
  out.gamma = gamma;

  // W_γ = A_γᵀ + Q A_γ⁻¹ G; E_0 = I + 2γ W_γ⁻ᵀ, G_0 = 2γ A_γ⁻¹ G W_γ⁻¹, H_0 = 2γ W_γ⁻¹ Q A_γ⁻¹.
  const Small AgT = (A - gamma * I).transpose();
  Small W_inv(n, n);
  track(invert(AgT + Q * Ag_inv * G, W_inv));
  if (min_rcond == 0.0) return out;
  Small E = I + 2.0 * gamma * W_inv.transpose();
  Small Gk = 2.0 * gamma * Ag_inv * G * W_inv;
  Small Hk = 2.0 * gamma * W_inv * Q * Ag_inv;
  symmetrize(Gk);
  symmetrize(Hk);

  Small Winv(n, n), Z1(n, n), Z2(n, n), EZ2(n, n);
  for (int k = 0; k < max_iterations; ++k) {
    const double rk = invert(I + Gk * Hk, Winv);
    track(rk);
    if (rk == 0.0) break;
    Z1.noalias() = Winv * E;
    Z2.noalias() = Winv * Gk;
    // H ← H + Eᵀ H W⁻¹ E, G ← G + E W⁻¹ G Eᵀ, E ← E W⁻¹ E.
    Small dH = E.transpose() * (Hk * Z1);
    EZ2.noalias() = E * Z2;
    Gk.noalias() += EZ2 * E.transpose();
    E = (E * Z1).eval();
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
  out.X = Hk;
  return out;
}

}  // namespace smc::linalg::detail
