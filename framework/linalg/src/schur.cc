#include <smc/base/error.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/schur.h>
#include <algorithm>
#include <complex>
#include <vector>

namespace smc::linalg {

namespace {

using Complex = std::complex<double>;

// Applies the unitary Z = [v0 -conj(v1); v1 conj(v0)] (‖v‖ = 1) to rows and columns k, k+1
// of S and to columns k, k+1 of U, so that M = U S Uᴴ keeps holding. With v an eigenvector of
// the 2x2 diagonal block for μ, the new S(k, k) is μ and S(k+1, k) vanishes.
void rotate(Eigen::MatrixXcd& S, Eigen::MatrixXcd& U, Eigen::Index k, Eigen::Vector2cd v) {
  v.normalize();
  Eigen::Matrix2cd Z;
  Z << v(0), -std::conj(v(1)), v(1), std::conj(v(0));
  S.middleRows(k, 2) = Z.adjoint() * S.middleRows(k, 2);
  S.middleCols(k, 2) = S.middleCols(k, 2) * Z;
  U.middleCols(k, 2) = U.middleCols(k, 2) * Z;
  S(k + 1, k) = Complex(0.0, 0.0);
}

// Swaps the adjacent diagonal entries k and k+1 of the upper triangular S (as ZTREXC does).
void swap_adjacent(Eigen::MatrixXcd& S, Eigen::MatrixXcd& U, Eigen::Index k) {
  const Complex t11 = S(k, k);
  const Complex t22 = S(k + 1, k + 1);
  const Eigen::Vector2cd v(S(k, k + 1), t22 - t11);  // eigenvector of the block for t22
  if (v.norm() == 0.0) return;  // equal eigenvalues, no coupling: nothing to swap.
  rotate(S, U, k, v);
  S(k, k) = t22;
  S(k + 1, k + 1) = t11;
}

// Real Schur form (quasi-triangular, 2x2 blocks for complex pairs) → complex Schur form, by one
// rotation per 2x2 block (as MATLAB's rsf2csf). Real QR iterations are several times cheaper
// than complex ones.
void real_to_complex_schur(Eigen::MatrixXcd& S, Eigen::MatrixXcd& U) {
  const Eigen::Index n = S.rows();
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (S(k + 1, k) == Complex(0.0, 0.0)) continue;
    const Complex a = S(k, k), b = S(k, k + 1), c = S(k + 1, k), d = S(k + 1, k + 1);
    const Complex half_trace = 0.5 * (a + d);
    const Complex disc = std::sqrt(0.25 * (a - d) * (a - d) + b * c);
    const Complex mu1 = half_trace + disc;
    const Complex mu2 = half_trace - disc;
    rotate(S, U, k, Eigen::Vector2cd(mu1 - d, c));
    S(k, k) = mu1;
    S(k + 1, k + 1) = mu2;
    ++k;  // the block is done; the next possible block starts at k + 2.
  }
}

}  // namespace

OrderedSchur ordered_schur(const Eigen::MatrixXd& M,
                           const std::function<bool(std::complex<double>)>& select) {
  if (M.rows() != M.cols()) throw InvalidArgument("ordered_schur needs a square matrix");
  if (!M.allFinite()) throw InvalidArgument("ordered_schur: matrix has NaN or infinite entries");
  const Eigen::Index n = M.rows();
  OrderedSchur result;
  if (n == 0) return result;
  const RealSchurForm schur = real_schur(M);
  result.U = schur.Q.cast<Complex>();
  result.S = schur.T.cast<Complex>();
  real_to_complex_schur(result.S, result.U);
  Eigen::Index placed = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!select(result.S(j, j))) continue;
    for (Eigen::Index k = j; k > placed; --k) swap_adjacent(result.S, result.U, k - 1);
    ++placed;
  }
  result.selected = placed;
  return result;
}

Eigen::VectorXcd sorted_by_real_part(const Eigen::VectorXcd& values) {
  std::vector<std::complex<double>> v(values.data(), values.data() + values.size());
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    if (a.real() != b.real()) return a.real() < b.real();
    return a.imag() > b.imag();
  });
  Eigen::VectorXcd out(values.size());
  for (Eigen::Index i = 0; i < out.size(); ++i) out(i) = v[static_cast<std::size_t>(i)];
  return out;
}

}  // namespace smc::linalg
