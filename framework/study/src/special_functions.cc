#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/study/special_functions.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace smc::study {

namespace {

// The continued fraction of I_x(a, b) (Numerical Recipes' betacf), by the modified Lentz
// method: x^a (1−x)^b / (a B(a, b)) times it is I_x(a, b). It converges fast for
// x < (a + 1) / (a + b + 2), in about √max(a, b) terms.
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  // Enough terms for a and b up to 10^9 and more (the samples of a Monte Carlo run).
  const double most = 1000.0 + 20.0 * std::sqrt(std::max(a, b));
  for (double m = 1.0; m <= most; m += 1.0) {
    const double m2 = 2.0 * m;
    // The even step.
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    // The odd step.
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) <= kEps) return h;
  }
  throw Error("regularized_incomplete_beta: the continued fraction did not converge for a = " +
              format_number(a) + ", b = " + format_number(b) + ", x = " + format_number(x) +
              " (an internal error: please report it)");
}

// Stirling's correction ln Γ(x) − ((x − 1/2) ln x − x + ln √(2π)), for x ≥ 1000 (the next
// term is below 1e-24 there).
double stirling_correction(double x) {
  const double r = 1.0 / x, r2 = r * r;
  return r * (1.0 / 12.0 - r2 * (1.0 / 360.0 - r2 / 1260.0));
}

// log B(a, b). std::lgamma of a positive argument: its sign is positive. When one argument
// is large, ln Γ(big) − ln Γ(big + small) by Stirling's series in a form without cancellation
// (lgamma's own values are then large, and their difference would lose digits: 1e-6
// relative at 10⁹).
double log_beta(double a, double b) {
  const double big = std::max(a, b), small = std::min(a, b);
  if (big < 1000.0) return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
  const double sum = big + small;
  return std::lgamma(small) - (big - 0.5) * std::log1p(small / big) - small * std::log(sum) +
         small + stirling_correction(big) - stirling_correction(sum);
}

// I_x(a, b) with y = 1 − x given as well (without the rounding of 1 − x when x is near 1).
double incomplete_beta(double a, double b, double x, double y) {
  if (x <= 0.0) return 0.0;
  if (y <= 0.0) return 1.0;
  // x^a y^b / B(a, b), in logarithms (each factor may underflow on its own).
  const double front = std::exp(a * std::log(x) + b * std::log(y) - log_beta(a, b));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, y) / b;
}

void require_positive(double v, const char* who, const char* name) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw InvalidArgument(std::string(who) + ": " + name + " = " + format_number(v) +
                          " must be a positive finite number");
  }
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  require_positive(a, "regularized_incomplete_beta", "a");
  require_positive(b, "regularized_incomplete_beta", "b");
  if (!(x >= 0.0 && x <= 1.0)) {
    throw InvalidArgument("regularized_incomplete_beta: x = " + format_number(x) +
                          " must lie in [0, 1]");
  }
  return incomplete_beta(a, b, x, 1.0 - x);
}

double student_t_two_sided(double t, double dof) {
  require_positive(dof, "student_t", "the degrees of freedom");
  if (std::isnan(t)) throw InvalidArgument("student_t: t is NaN");
  if (std::isinf(t)) return 0.0;
  const double t2 = t * t;
  // x = dof / (dof + t²) and 1 − x = t² / (dof + t²), each without cancellation.
  return incomplete_beta(0.5 * dof, 0.5, dof / (dof + t2), t2 / (dof + t2));
}

double student_t_cdf(double t, double dof) {
  const double tail = 0.5 * student_t_two_sided(t, dof);
  return t > 0.0 ? 1.0 - tail : tail;
}

}  // namespace smc::study
