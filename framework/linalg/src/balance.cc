#include <smc/base/error.h>
#include <smc/linalg/balance.h>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace smc::linalg {

namespace {

constexpr double kWorthwhile = 0.95;  // apply a scaling only if it shrinks c + r by 5 %
constexpr int kMaxExponent = 500;     // |log2 d_i| stays below this: no over- or underflow
constexpr int kMaxSweeps = 100;       // a safety net; convergence takes a handful

// ⌊log2 x⌋ for a positive normal x (from the IEEE exponent field; cheaper than std::ilogb).
int binary_exponent(double x) {
  return static_cast<int>((std::bit_cast<std::uint64_t>(x) >> 52) & 0x7ff) - 1023;
}

// 2^e for |e| ≤ 1022, exactly.
double power_of_two(int e) {
  return std::bit_cast<double>(static_cast<std::uint64_t>(e + 1023) << 52);
}

}  // namespace

Eigen::VectorXd balance(Eigen::MatrixXd& M) {
  if (M.rows() != M.cols()) throw InvalidArgument("balance needs a square matrix");
  if (!M.allFinite()) throw InvalidArgument("balance: matrix has NaN or infinite entries");
  const Eigen::Index n = M.rows();
  Eigen::VectorXi exponent = Eigen::VectorXi::Zero(n);
  // Parlett-Reinsch with off-diagonal 1-norms: scaling row i by 1/f and column i by f changes
  // exactly the entries summed in r and c, so every accepted scaling lowers the off-diagonal
  // 1-norm of M by at least 5 % of c + r, and the sweeps terminate.
  bool changed = true;
  for (int sweep = 0; sweep < kMaxSweeps && changed; ++sweep) {
    changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double* col = M.col(i).data();
      const double* row = M.data() + i;  // row i, stride n
      double c = 0.0;
      double r = 0.0;
      for (Eigen::Index k = 0; k < i; ++k) c += std::abs(col[k]);
      for (Eigen::Index k = i + 1; k < n; ++k) c += std::abs(col[k]);
      for (Eigen::Index k = 0; k < i; ++k) r += std::abs(row[k * n]);
      for (Eigen::Index k = i + 1; k < n; ++k) r += std::abs(row[k * n]);
      if (c == 0.0 || r == 0.0 || !std::isfinite(c + r)) continue;
      // f = 2^e with f² ≈ r / c balances c f against r / f; e from the binary exponents,
      // halved toward zero (so a ratio of 4 or more always gets a worthwhile scaling).
      int e = (binary_exponent(r) - binary_exponent(c)) / 2;
      e = std::clamp(exponent(i) + e, -kMaxExponent, kMaxExponent) - exponent(i);
      if (e == 0) continue;
      const double f = power_of_two(e);
      if (c * f + r / f >= kWorthwhile * (c + r)) continue;
      exponent(i) += e;
      const double g = power_of_two(-e);
      double* scaled_row = M.data() + i;
      for (Eigen::Index k = 0; k < n; ++k) scaled_row[k * n] *= g;
      double* scaled_col = M.col(i).data();
      for (Eigen::Index k = 0; k < n; ++k) scaled_col[k] *= f;
      changed = true;
    }
  }
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) d(i) = power_of_two(exponent(i));
  return d;
}

}  // namespace smc::linalg
