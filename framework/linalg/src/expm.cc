#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/linalg/balance.h>
#include <smc/linalg/expm.h>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "factor.h"

namespace smc::linalg {

namespace {

// θ_m of Higham (2005): the largest ‖A‖₁ for which the [m/m] Padé approximant has
// backward error ≤ 2⁻⁵³.
constexpr std::array<double, 4> kTheta = {1.495585217958292e-2, 2.539398330063230e-1,
                                          9.504178996162932e-1, 2.097847961257068e0};
constexpr double kTheta13 = 5.371920351148152e0;
constexpr int kMaxSquarings = 1000;

// Coefficients b_j of the numerator p_m(x) = Σ b_j x^j of the [m/m] Padé approximant of eˣ,
// scaled to integers (the denominator is p_m(−x)).
constexpr std::array<double, 4> kB3 = {120.0, 60.0, 12.0, 1.0};
constexpr std::array<double, 6> kB5 = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0};
constexpr std::array<double, 8> kB7 = {17297280.0, 8648640.0, 1995840.0, 277200.0,
                                       25200.0,    1512.0,    56.0,      1.0};
constexpr std::array<double, 10> kB9 = {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0,
                                        30270240.0,    2162160.0,    110880.0,     3960.0,
                                        90.0,          1.0};
constexpr std::array<double, 14> kB13 = {64764752532480000.0,
                                         32382376266240000.0,
                                         7771770303897600.0,
                                         1187353796428800.0,
                                         129060195264000.0,
                                         10559470521600.0,
                                         670442572800.0,
                                         33522128640.0,
                                         1323241920.0,
                                         40840800.0,
                                         960960.0,
                                         16380.0,
                                         182.0,
                                         1.0};

double norm1(const Eigen::MatrixXd& A) {
  return A.cwiseAbs().colwise().sum().maxCoeff();
}

// r_m(A) = (V − U)⁻¹ (V + U) with U the odd and V the even part of p_m(A), by partial-pivot LU.
Eigen::MatrixXd pade_quotient(const Eigen::MatrixXd& U, const Eigen::MatrixXd& V) {
  const detail::Lu<double> lu(V - U);
  return lu.solve(V + U);
}

// r_m for m ≤ 9: U = A Σ b_{2j+1} A^{2j}, V = Σ b_{2j} A^{2j}, from the even powers of A.
template <std::size_t K>
Eigen::MatrixXd pade_low(const Eigen::MatrixXd& A, const std::array<double, K>& b) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd A2 = A * A;
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);  // A^{2j}
  Eigen::MatrixXd odd = b[1] * power;
  Eigen::MatrixXd V = b[0] * power;
  for (std::size_t j = 2; j + 1 < K; j += 2) {
    power = (power * A2).eval();
    odd += b[j + 1] * power;
    V += b[j] * power;
  }
  return pade_quotient(A * odd, V);
}

// r_13 with Higham's evaluation from A², A⁴, A⁶ (six matrix products in all).
Eigen::MatrixXd pade13(const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  const auto& b = kB13;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd A2 = A * A;
  const Eigen::MatrixXd A4 = A2 * A2;
  const Eigen::MatrixXd A6 = A4 * A2;
  const Eigen::MatrixXd odd_high = b[13] * A6 + b[11] * A4 + b[9] * A2;
  const Eigen::MatrixXd odd = A6 * odd_high + b[7] * A6 + b[5] * A4 + b[3] * A2 + b[1] * I;
  const Eigen::MatrixXd even_high = b[12] * A6 + b[10] * A4 + b[8] * A2;
  const Eigen::MatrixXd V = A6 * even_high + b[6] * A6 + b[4] * A4 + b[2] * A2 + b[0] * I;
  return pade_quotient(A * odd, V);
}

// e^A by the Padé degree that ‖A‖₁ allows, or by scaling, r₁₃ and squaring.
Eigen::MatrixXd scaled_pade(const Eigen::MatrixXd& A) {
  const double norm = norm1(A);
  if (norm <= kTheta[0]) return pade_low(A, kB3);
  if (norm <= kTheta[1]) return pade_low(A, kB5);
  if (norm <= kTheta[2]) return pade_low(A, kB7);
  if (norm <= kTheta[3]) return pade_low(A, kB9);
  // s = ⌈log₂(‖A‖₁ / θ₁₃)⌉, so that ‖A / 2ˢ‖₁ ≤ θ₁₃; the scaling by 2⁻ˢ is exact.
  const double ratio = norm / kTheta13;
  const double s_real =
      std::isfinite(ratio) ? std::ceil(std::log2(ratio)) : std::numeric_limits<double>::infinity();
  if (!(s_real <= kMaxSquarings)) {
    throw InvalidArgument("expm: ‖A‖₁ = " + format_number(norm) +
                          " needs more than 1000 squarings; e^A would overflow or lose all "
                          "accuracy. Scale the problem (e.g. a shorter time step)");
  }
  const int s = static_cast<int>(std::max(0.0, s_real));
  Eigen::MatrixXd E = pade13(A * std::ldexp(1.0, -s));
  for (int k = 0; k < s && E.allFinite(); ++k) E = (E * E).eval();
  return E;
}

}  // namespace

Eigen::MatrixXd expm(const Eigen::MatrixXd& A) {
  if (A.rows() != A.cols()) {
    throw InvalidArgument("expm: A must be square, got " + std::to_string(A.rows()) + "x" +
                          std::to_string(A.cols()));
  }
  if (!A.allFinite()) throw InvalidArgument("expm: A has NaN or infinite entries");
  if (A.size() == 0) return A;

  // Balancing, D⁻¹ A D with D a diagonal of powers of 2, is exact. Where it lowers ‖A‖₁ it
  // lowers s, and a badly scaled A (entries of very different sizes) loses much less to the
  // squarings; elsewhere it is skipped (it can raise the norm of a well-scaled A).
  Eigen::MatrixXd balanced = A;
  const Eigen::VectorXd d = balance(balanced);
  Eigen::MatrixXd E;
  if (norm1(balanced) < norm1(A)) {
    E = d.asDiagonal() * scaled_pade(balanced) * d.cwiseInverse().asDiagonal();
  } else {
    E = scaled_pade(A);
  }
  if (!E.allFinite()) {
    throw InvalidArgument("expm: e^A overflows (‖A‖₁ = " + format_number(norm1(A)) +
                          "): its entries exceed the range of double (about 1.8e308). Scale the "
                          "problem (e.g. a shorter time step)");
  }
  return E;
}

}  // namespace smc::linalg
