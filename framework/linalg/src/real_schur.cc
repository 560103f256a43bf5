#include <smc/base/error.h>
#include <smc/linalg/balance.h>
#include <smc/linalg/real_schur.h>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "small_dense.h"

namespace smc::linalg {

namespace {

using detail::make_reflector;
using Eigen::Index;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kSafeMin = std::numeric_limits<double>::min();
constexpr int kExceptionalEvery = 10;  // iterations without deflation before an ad hoc shift

// M(:, c0:c0+k) ← M(:, c0:c0+k) (I − τ v vᵀ) for rows [r0, r1), using w as workspace.
void reflect_cols(Eigen::MatrixXd& M, Index c0, Index k, const double* __restrict v, double tau,
                  Index r0, Index r1, double* __restrict w) {
  std::fill(w + r0, w + r1, 0.0);
  for (Index j = 0; j < k; ++j) {
    const double* __restrict col = M.col(c0 + j).data();
    const double vj = v[j];
    for (Index i = r0; i < r1; ++i) w[i] += col[i] * vj;
  }
  for (Index j = 0; j < k; ++j) {
    double* __restrict col = M.col(c0 + j).data();
    const double f = tau * v[j];
    for (Index i = r0; i < r1; ++i) col[i] -= f * w[i];
  }
}

// Householder reduction H = Qᵀ M Q to upper Hessenberg form, in place; Q accumulated when not
// null (it must hold the identity on entry). Entries below the subdiagonal are set to zero.
void hessenberg(Eigen::MatrixXd& H, Eigen::MatrixXd* Q) {
  const Index n = H.rows();
  // Workspace: on the stack for the small matrices this is written for.
  constexpr Index kStack = 64;
  double stack[2 * kStack];
  std::vector<double> heap(n > kStack ? 2 * n : 0);
  double* v = n > kStack ? heap.data() : stack;
  double* w = v + (n > kStack ? n : kStack);
  for (Index k = 0; k + 2 < n; ++k) {
    const Index len = n - k - 1;
    double* x = &H(k + 1, k);
    const double tau = make_reflector(x, len);
    if (tau == 0.0) continue;
    v[0] = 1.0;
    for (Index i = 1; i < len; ++i) {
      v[i] = x[i];
      x[i] = 0.0;
    }
    // From the left on rows k+1.., columns k+1.. (column k is done: β e₀).
    for (Index j = k + 1; j < n; ++j) {
      double* col = &H(k + 1, j);
      double s = 0.0;
      for (Index i = 0; i < len; ++i) s += v[i] * col[i];
      s *= tau;
      for (Index i = 0; i < len; ++i) col[i] -= s * v[i];
    }
    // From the right on every row, columns k+1..
    reflect_cols(H, k + 1, len, v, tau, 0, n, w);
    if (Q != nullptr) reflect_cols(*Q, k + 1, len, v, tau, 1, n, w);
  }
}

// The reflector I − τ v vᵀ with v = (1, v2, v3) of a bulge-chasing step (v3 = 0 for the last,
// 2-long one), applied to triples (a, b, c) of entries: one row triple at a time, or whole
// columns (disjoint arrays, so the compiler may vectorize the loops).
struct Reflector3 {
  double v2, v3, tau;

  void apply(double* a, double* b, double* c) const {
    const double s = tau * (*a + v2 * *b + v3 * *c);
    *a -= s;
    *b -= s * v2;
    *c -= s * v3;
  }
  void apply2(double* a, double* b) const {
    const double s = tau * (*a + v2 * *b);
    *a -= s;
    *b -= s * v2;
  }
  void apply_cols(double* __restrict a, double* __restrict b, double* __restrict c, Index r0,
                  Index r1) const {
    for (Index r = r0; r < r1; ++r) {
      const double s = tau * (a[r] + v2 * b[r] + v3 * c[r]);
      a[r] -= s;
      b[r] -= s * v2;
      c[r] -= s * v3;
    }
  }
  void apply_cols2(double* __restrict a, double* __restrict b, Index r0, Index r1) const {
    for (Index r = r0; r < r1; ++r) {
      const double s = tau * (a[r] + v2 * b[r]);
      a[r] -= s;
      b[r] -= s * v2;
    }
  }
};

// Shifts of one double-shift QR step: the pair (r1, ±i1) or the real pair (r1, r2).
struct Shifts {
  double re1 = 0.0, im1 = 0.0, re2 = 0.0, im2 = 0.0;
};

// Eigenvalues of [h11 h12; h21 h22] as Francis shifts; of two real ones, the one closer to h22
// is used twice (as xLAHQR does).
Shifts shifts_of(double h11, double h12, double h21, double h22) {
  Shifts sh;
  const double s = std::abs(h11) + std::abs(h12) + std::abs(h21) + std::abs(h22);
  if (s == 0.0) return sh;
  h11 /= s;
  h12 /= s;
  h21 /= s;
  h22 /= s;
  const double tr = 0.5 * (h11 + h22);
  const double det = (h11 - tr) * (h22 - tr) - h12 * h21;
  const double root = std::sqrt(std::abs(det));
  if (det >= 0.0) {
    sh.re1 = sh.re2 = tr * s;
    sh.im1 = root * s;
    sh.im2 = -sh.im1;
  } else {
    const double r1 = tr + root;
    const double r2 = tr - root;
    sh.re1 = sh.re2 = (std::abs(r1 - h22) <= std::abs(r2 - h22) ? r1 : r2) * s;
  }
  return sh;
}

// Francis double-shift QR on the upper Hessenberg H until it is quasi-triangular in standard
// form. With `full` the whole of H is updated (Schur form T) and Z (if not null) accumulates the
// transformations; without it only the active window is (eigenvalues only). The eigenvalues are
// written to `values` when it is not null. Returns false when an eigenvalue needs more than
// 30·max(10, n) iterations.
bool francis_qr(Eigen::MatrixXd& H, Eigen::MatrixXd* Z, bool full, std::complex<double>* values) {
  const Index n = H.rows();
  if (n == 0) return true;
  for (Index j = 0; j + 2 < n; ++j) {
    for (Index i = j + 2; i < n; ++i) H(i, j) = 0.0;
  }
  const double ulp = kEps;
  const double small = kSafeMin * (static_cast<double>(n) / ulp);
  const int max_iterations = 30 * static_cast<int>(std::max<Index>(10, n));
  Index row_begin = 0;  // rows [row_begin, i] / columns [l, col_last] updated by each step
  Index col_last = n - 1;
  int since_deflation = 0;

  Index i = n - 1;
  while (i >= 0) {
    Index l = 0;
    bool deflated = false;
    for (int its = 0; its <= max_iterations; ++its) {
      // Look for a negligible subdiagonal entry H(k, k−1), k in (l, i].
      Index k = i;
      for (; k > l; --k) {
        const double sub = std::abs(H(k, k - 1));
        if (sub <= small) break;
        double tst = std::abs(H(k - 1, k - 1)) + std::abs(H(k, k));
        if (tst == 0.0) {
          if (k - 2 >= l) tst += std::abs(H(k - 1, k - 2));
          if (k + 1 <= i) tst += std::abs(H(k + 1, k));
        }
        if (sub <= ulp * tst) {
          // Ahues-Tisseur: compare against the local 2×2 problem, not only the diagonal.
          const double up = std::abs(H(k - 1, k));
          const double ab = std::max(sub, up);
          const double ba = std::min(sub, up);
          const double dd = std::abs(H(k - 1, k - 1) - H(k, k));
          const double aa = std::max(std::abs(H(k, k)), dd);
          const double bb = std::min(std::abs(H(k, k)), dd);
          const double s = aa + ab;
          if (ba * (ab / s) <= std::max(small, ulp * (bb * (aa / s)))) break;
        }
      }
      l = k;
      if (l > 0) H(l, l - 1) = 0.0;
      if (l >= i - 1) {
        deflated = true;
        break;
      }
      ++since_deflation;
      if (!full) {
        row_begin = l;
        col_last = i;
      }

      Shifts sh;
      if (since_deflation % (2 * kExceptionalEvery) == 0) {
        const double s = std::abs(H(i, i - 1)) + std::abs(H(i - 1, i - 2));
        const double h = 0.75 * s + H(i, i);
        sh = shifts_of(h, -0.4375 * s, s, h);
      } else if (since_deflation % kExceptionalEvery == 0) {
        const double s = std::abs(H(l + 1, l)) + std::abs(H(l + 2, l + 1));
        const double h = 0.75 * s + H(l, l);
        sh = shifts_of(h, -0.4375 * s, s, h);
      } else {
        sh = shifts_of(H(i - 1, i - 1), H(i - 1, i), H(i, i - 1), H(i, i));
      }

      // Start the bulge at the lowest m where two consecutive subdiagonals are small enough.
      double v[3];
      Index m = i - 2;
      for (;; --m) {
        const double h21 = H(m + 1, m);
        double s = std::abs(H(m, m) - sh.re2) + std::abs(sh.im2) + std::abs(h21);
        const double h21s = h21 / s;
        v[0] = h21s * H(m, m + 1) + (H(m, m) - sh.re1) * ((H(m, m) - sh.re2) / s) -
               sh.im1 * (sh.im2 / s);
        v[1] = h21s * (H(m, m) + H(m + 1, m + 1) - sh.re1 - sh.re2);
        v[2] = h21s * H(m + 2, m + 1);
        s = std::abs(v[0]) + std::abs(v[1]) + std::abs(v[2]);
        v[0] /= s;
        v[1] /= s;
        v[2] /= s;
        if (m == l) break;
        const double h00 = std::abs(H(m, m - 1)) * (std::abs(v[1]) + std::abs(v[2]));
        const double h01 = std::abs(v[0]) * (std::abs(H(m - 1, m - 1)) + std::abs(H(m, m)) +
                                             std::abs(H(m + 1, m + 1)));
        if (h00 <= ulp * h01) break;
      }

      // Chase the bulge from m down to i.
      for (Index kk = m; kk < i; ++kk) {
        const Index nr = std::min<Index>(3, i - kk + 1);
        if (kk > m) {
          for (Index r = 0; r < nr; ++r) v[r] = H(kk + r, kk - 1);
        }
        const double t1 = make_reflector(v, nr);
        if (kk > m) {
          H(kk, kk - 1) = v[0];
          H(kk + 1, kk - 1) = 0.0;
          if (kk < i - 1) H(kk + 2, kk - 1) = 0.0;
        } else if (m > l) {
          // The reflector also rescales H(m, m−1); (1 − τ) instead of a sign flip stays right
          // when v(1..) underflows.
          H(kk, kk - 1) *= 1.0 - t1;
        }
        if (nr == 3) {
          const Reflector3 p{v[1], v[2], t1};
          double* h = &H(kk, kk);
          for (Index j = kk; j <= col_last; ++j, h += n) p.apply(h, h + 1, h + 2);
          p.apply_cols(H.col(kk).data(), H.col(kk + 1).data(), H.col(kk + 2).data(), row_begin,
                       std::min(kk + 3, i) + 1);
          if (Z != nullptr) {
            p.apply_cols(Z->col(kk).data(), Z->col(kk + 1).data(), Z->col(kk + 2).data(), 0, n);
          }
        } else if (nr == 2) {
          const Reflector3 p{v[1], 0.0, t1};
          double* h = &H(kk, kk);
          for (Index j = kk; j <= col_last; ++j, h += n) p.apply2(h, h + 1);
          p.apply_cols2(H.col(kk).data(), H.col(kk + 1).data(), row_begin, i + 1);
          if (Z != nullptr) p.apply_cols2(Z->col(kk).data(), Z->col(kk + 1).data(), 0, n);
        }
      }
    }
    if (!deflated) return false;

    if (l == i) {
      if (values != nullptr) values[i] = H(i, i);
    } else {
      // A 2×2 block at i−1: standard form, and its rotation applied to the rest.
      if (full) {
        detail::standardize_block(H, Z, i - 1, 0, n);
      } else {
        detail::standardize_2x2(H(i - 1, i - 1), H(i - 1, i), H(i, i - 1), H(i, i));
      }
      if (values != nullptr) {
        const double im = H(i, i - 1) == 0.0
                              ? 0.0
                              : std::sqrt(std::abs(H(i - 1, i))) * std::sqrt(std::abs(H(i, i - 1)));
        values[i - 1] = std::complex<double>(H(i - 1, i - 1), im);
        values[i] = std::complex<double>(H(i, i), -im);
      }
    }
    since_deflation = 0;
    i = l - 1;
  }
  return true;
}

[[noreturn]] void throw_not_converged(const char* who, Index n) {
  throw InvalidArgument(std::string(who) + ": the QR iteration did not converge for this " +
                        std::to_string(n) + "x" + std::to_string(n) + " matrix");
}

}  // namespace

RealSchurForm real_schur(const Eigen::MatrixXd& M) {
  if (M.rows() != M.cols()) throw InvalidArgument("real_schur needs a square matrix");
  if (!M.allFinite()) throw InvalidArgument("real_schur: matrix has NaN or infinite entries");
  const Index n = M.rows();
  RealSchurForm s;
  s.T = M;
  s.Q = Eigen::MatrixXd::Identity(n, n);
  hessenberg(s.T, &s.Q);
  if (!francis_qr(s.T, &s.Q, true, nullptr)) throw_not_converged("real_schur", n);
  return s;
}

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& M) {
  if (M.rows() != M.cols()) throw InvalidArgument("eigenvalues needs a square matrix");
  const Index n = M.rows();
  if (!M.allFinite()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return Eigen::VectorXcd::Constant(n, std::complex<double>(nan, nan));
  }
  Eigen::MatrixXd H = M;
  balance(H);
  hessenberg(H, nullptr);
  Eigen::VectorXcd values(n);
  if (!francis_qr(H, nullptr, false, values.data())) throw_not_converged("eigenvalues", n);
  return values;
}

Eigen::VectorXcd schur_eigenvalues(const Eigen::MatrixXd& T) {
  if (T.rows() != T.cols()) throw InvalidArgument("schur_eigenvalues needs a square matrix");
  const Index n = T.rows();
  Eigen::VectorXcd values(n);
  for (Index k = 0; k < n; ++k) {
    if (k + 1 < n && T(k + 1, k) != 0.0) {
      const double im = std::sqrt(std::abs(T(k, k + 1))) * std::sqrt(std::abs(T(k + 1, k)));
      values(k) = std::complex<double>(T(k, k), im);
      values(k + 1) = std::complex<double>(T(k + 1, k + 1), -im);
      ++k;
    } else {
      values(k) = std::complex<double>(T(k, k), 0.0);
    }
  }
  return values;
}

}  // namespace smc::linalg
