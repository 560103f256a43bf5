#include <smc/error.h>
#include <smc/linalg/schur.h>
#include <Eigen/Eigenvalues>
#include <algorithm>

namespace smc::linalg {

namespace {

using Complex = std::complex<double>;

// Swaps the adjacent diagonal entries k and k+1 of the upper triangular S by a unitary
// rotation Z built from the eigenvector of the second entry, updating U so M = U S Uᴴ holds.
void swap_adjacent(Eigen::MatrixXcd& S, Eigen::MatrixXcd& U, Eigen::Index k) {
  const Complex t11 = S(k, k);
  const Complex t22 = S(k + 1, k + 1);
  Eigen::Vector2cd v(S(k, k + 1), t22 - t11);
  const double norm = v.norm();
  if (norm == 0.0) return;  // equal eigenvalues with a zero coupling: nothing to swap.
  v /= norm;
  Eigen::Matrix2cd Z;
  Z << v(0), -std::conj(v(1)), v(1), std::conj(v(0));
  S.middleRows(k, 2) = Z.adjoint() * S.middleRows(k, 2);
  S.middleCols(k, 2) = S.middleCols(k, 2) * Z;
  U.middleCols(k, 2) = U.middleCols(k, 2) * Z;
  S(k, k) = t22;
  S(k + 1, k + 1) = t11;
  S(k + 1, k) = Complex(0.0, 0.0);
}

}  // namespace

OrderedSchur ordered_schur(const Eigen::MatrixXd& M,
                           const std::function<bool(std::complex<double>)>& select) {
  if (M.rows() != M.cols()) throw InvalidArgument("ordered_schur needs a square matrix");
  if (!M.allFinite()) throw InvalidArgument("ordered_schur: matrix has NaN or infinite entries");
  const Eigen::Index n = M.rows();
  OrderedSchur result;
  if (n == 0) return result;
  Eigen::ComplexSchur<Eigen::MatrixXcd> schur(M.cast<Complex>());
  if (schur.info() != Eigen::Success) {
    throw InvalidArgument("ordered_schur: the QR iteration did not converge");
  }
  result.U = schur.matrixU();
  result.S = schur.matrixT();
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
