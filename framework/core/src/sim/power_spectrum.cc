#include "sim/power_spectrum.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace smc::detail {

namespace {

// A length's tables and work space: the twiddles of the complex transform, stage by stage
// (entry h + j is e^{−2πij/2h} for the stage of butterflies h apart, j < h), e^{−2πik/N} of the
// split (k ≤ M), the bit reversal of M indices, and the data.
struct Plan {
  std::size_t N = 0;
  std::vector<double> wr, wi;  // Complex transform, M entries (entry 0 unused).
  std::vector<double> sr, si;  // Split, M + 1 entries.
  std::vector<std::size_t> reversed;
  std::vector<double> re, im;  // The M complex values, transformed in place.

  void make(std::size_t n) {
    N = n;
    const std::size_t M = n / 2;
    const double two_pi = 2.0 * std::numbers::pi;
    wr.assign(std::max<std::size_t>(M, 1), 0.0);
    wi.assign(std::max<std::size_t>(M, 1), 0.0);
    for (std::size_t h = 1; h < M; h *= 2) {
      for (std::size_t j = 0; j < h; ++j) {
        const double a = two_pi * static_cast<double>(j) / static_cast<double>(2 * h);
        wr[h + j] = std::cos(a);
        wi[h + j] = -std::sin(a);
      }
    }
    sr.resize(M + 1);
    si.resize(M + 1);
    for (std::size_t k = 0; k <= M; ++k) {
      const double a = two_pi * static_cast<double>(k) / static_cast<double>(n);
      sr[k] = std::cos(a);
      si[k] = -std::sin(a);
    }
    reversed.resize(M);
    std::size_t bits = 0;
    while ((std::size_t{1} << bits) < M) ++bits;
    for (std::size_t i = 0; i < M; ++i) {
      std::size_t r = 0;
      for (std::size_t b = 0; b < bits; ++b) r |= ((i >> b) & 1U) << (bits - 1 - b);
      reversed[i] = r;
    }
    re.resize(M);
    im.resize(M);
  }
};

// In-place radix-2 decimation in time on (re, im), input already in bit-reversed order.
void transform(Plan& p) {
  const std::size_t M = p.re.size();
  double* re = p.re.data();
  double* im = p.im.data();
  // Butterflies one apart: the twiddle is 1.
  for (std::size_t start = 0; start + 1 < M; start += 2) {
    const double tr = re[start + 1], ti = im[start + 1];
    re[start + 1] = re[start] - tr;
    im[start + 1] = im[start] - ti;
    re[start] += tr;
    im[start] += ti;
  }
  for (std::size_t half = 2; half < M; half *= 2) {
    const double* wr = p.wr.data() + half;
    const double* wi = p.wi.data() + half;
    for (std::size_t start = 0; start < M; start += 2 * half) {
      double* ar = re + start;
      double* ai = im + start;
      double* br = ar + half;
      double* bi = ai + half;
      for (std::size_t j = 0; j < half; ++j) {
        const double c = wr[j];
        const double s = wi[j];
        const double tr = c * br[j] - s * bi[j];
        const double ti = c * bi[j] + s * br[j];
        br[j] = ar[j] - tr;
        bi[j] = ai[j] - ti;
        ar[j] += tr;
        ai[j] += ti;
      }
    }
  }
}

}  // namespace

void power_spectrum(const double* x, std::size_t N, double* power) {
  thread_local Plan plan;
  if (plan.N != N) plan.make(N);
  const std::size_t M = N / 2;
  for (std::size_t j = 0; j < M; ++j) {
    const std::size_t r = plan.reversed[j];
    plan.re[r] = x[2 * j];
    plan.im[r] = x[2 * j + 1];
  }
  transform(plan);
  // With Z the transform of z_j = x_{2j} + i x_{2j+1}: E_k = (Z_k + conj Z_{M−k}) / 2 and
  // O_k = (Z_k − conj Z_{M−k}) / 2i are the transforms of the even and odd samples, and
  // X_k = E_k + e^{−2πik/N} O_k.
  for (std::size_t k = 0; k <= M; ++k) {
    const std::size_t a = k % M;
    const std::size_t b = (M - k) % M;
    const double zr = plan.re[a], zi = plan.im[a];
    const double cr = plan.re[b], ci = -plan.im[b];  // conj Z_{M−k}
    const double er = 0.5 * (zr + cr), ei = 0.5 * (zi + ci);
    const double dr = 0.5 * (zr - cr), di = 0.5 * (zi - ci);
    const double orr = di, oi = -dr;  // (d) / i
    const double xr = er + plan.sr[k] * orr - plan.si[k] * oi;
    const double xi = ei + plan.sr[k] * oi + plan.si[k] * orr;
    power[k] = xr * xr + xi * xi;
  }
}

}  // namespace smc::detail
