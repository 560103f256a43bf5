#include "sim/power_spectrum.h"

#include <algorithm>
#include <array>
#include <bit>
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

// (a, b) ← (a + w b, a − w b) for the twiddle w = c + i s.
inline void butterfly(double& ar, double& ai, double& br, double& bi, double c, double s) {
  const double tr = c * br - s * bi;
  const double ti = c * bi + s * br;
  br = ar - tr;
  bi = ai - ti;
  ar += tr;
  ai += ti;
}

// The butterflies of one stage within one block: a ± w b for the `half` pairs (a_j, b_j). The
// two halves never overlap, so the loop vectorizes without run-time alias checks.
void butterflies(double* __restrict ar, double* __restrict ai, double* __restrict br,
                 double* __restrict bi, const double* __restrict wr, const double* __restrict wi,
                 std::size_t half) {
  for (std::size_t j = 0; j < half; ++j) butterfly(ar[j], ai[j], br[j], bi[j], wr[j], wi[j]);
}

// Two stages in one pass within one block of 4h: the butterflies h apart with twiddles w1 (h
// entries), then those 2h apart with w2 (2h entries). The same operations, in the same order per
// value, as the two stages run one after the other, with half the loads and stores.
void butterflies_twice(double* __restrict r0, double* __restrict i0, double* __restrict r1,
                       double* __restrict i1, double* __restrict r2, double* __restrict i2,
                       double* __restrict r3, double* __restrict i3, const double* __restrict w1r,
                       const double* __restrict w1i, const double* __restrict w2r,
                       const double* __restrict w2i, std::size_t h) {
  for (std::size_t j = 0; j < h; ++j) {
    double ar = r0[j], ai = i0[j], br = r1[j], bi = i1[j];
    double cr = r2[j], ci = i2[j], dr = r3[j], di = i3[j];
    butterfly(ar, ai, br, bi, w1r[j], w1i[j]);
    butterfly(cr, ci, dr, di, w1r[j], w1i[j]);
    butterfly(ar, ai, cr, ci, w2r[j], w2i[j]);
    butterfly(br, bi, dr, di, w2r[j + h], w2i[j + h]);
    r0[j] = ar;
    i0[j] = ai;
    r1[j] = br;
    i1[j] = bi;
    r2[j] = cr;
    i2[j] = ci;
    r3[j] = dr;
    i3[j] = di;
  }
}

// In-place radix-2 decimation in time on (re, im), input already in bit-reversed order.
void transform(Plan& p) {
  const std::size_t M = p.re.size();
  double* re = p.re.data();
  double* im = p.im.data();
  std::size_t half = 1;
  if (M >= 4) {
    // The stages of butterflies one and two apart in one pass over blocks of four: their
    // twiddles are 1 and −i, which need no products.
    for (std::size_t q = 0; q < M; q += 4) {
      const double a0r = re[q] + re[q + 1], a0i = im[q] + im[q + 1];
      const double a1r = re[q] - re[q + 1], a1i = im[q] - im[q + 1];
      const double a2r = re[q + 2] + re[q + 3], a2i = im[q + 2] + im[q + 3];
      const double a3r = re[q + 2] - re[q + 3], a3i = im[q + 2] - im[q + 3];
      re[q] = a0r + a2r;
      im[q] = a0i + a2i;
      re[q + 2] = a0r - a2r;
      im[q + 2] = a0i - a2i;
      re[q + 1] = a1r + a3i;  // a1 + (−i) a3
      im[q + 1] = a1i - a3r;
      re[q + 3] = a1r - a3i;
      im[q + 3] = a1i + a3r;
    }
    half = 4;
  } else if (M == 2) {
    const double tr = re[1], ti = im[1];
    re[1] = re[0] - tr;
    im[1] = im[0] - ti;
    re[0] += tr;
    im[0] += ti;
    half = 2;
  }
  const double* wr = p.wr.data();
  const double* wi = p.wi.data();
  for (; 4 * half <= M; half *= 4) {  // Stages in pairs while two remain.
    const std::size_t h = half;
    for (std::size_t q = 0; q < M; q += 4 * h) {
      butterflies_twice(re + q, im + q, re + q + h, im + q + h, re + q + 2 * h, im + q + 2 * h,
                        re + q + 3 * h, im + q + 3 * h, wr + h, wi + h, wr + 2 * h, wi + 2 * h, h);
    }
  }
  if (half < M) {  // The last stage alone.
    for (std::size_t start = 0; start < M; start += 2 * half) {
      butterflies(re + start, im + start, re + start + half, im + start + half, wr + half,
                  wi + half, half);
    }
  }
}

}  // namespace

void power_spectrum(const double* x, std::size_t N, double* power) {
  // One plan per length (N is a power of two): a run's whole record and its chatter window
  // alternate two lengths, and one cached plan recomputed its tables at every call (sincos
  // was a sixth of a study's time).
  thread_local std::array<Plan, 64> plans;
  Plan& plan = plans[static_cast<std::size_t>(std::countr_zero(N))];
  if (plan.N != N) plan.make(N);
  const std::size_t M = N / 2;
  // Gathered (bit reversal is its own inverse): loads from scattered places overlap, where
  // stores to them queued up behind each other (this loop took half the transform's time).
  for (std::size_t j = 0; j < M; ++j) {
    const std::size_t r = plan.reversed[j];
    plan.re[j] = x[2 * r];
    plan.im[j] = x[2 * r + 1];
  }
  transform(plan);
  // With Z the transform of z_j = x_{2j} + i x_{2j+1}: E_k = (Z_k + conj Z_{M−k}) / 2 and
  // O_k = (Z_k − conj Z_{M−k}) / 2i are the transforms of the even and odd samples, and
  // X_k = E_k + e^{−2πik/N} O_k.
  // Bin k pairs Z_a, a = k mod M, with Z_b, b = (M − k) mod M.
  const auto bin = [&](std::size_t k, std::size_t a, std::size_t b) {
    const double zr = plan.re[a], zi = plan.im[a];
    const double cr = plan.re[b], ci = -plan.im[b];  // conj Z_{M−k}
    const double er = 0.5 * (zr + cr), ei = 0.5 * (zi + ci);
    const double dr = 0.5 * (zr - cr), di = 0.5 * (zi - ci);
    const double orr = di, oi = -dr;  // (d) / i
    const double xr = er + plan.sr[k] * orr - plan.si[k] * oi;
    const double xi = ei + plan.sr[k] * oi + plan.si[k] * orr;
    power[k] = xr * xr + xi * xi;
  };
  bin(0, 0, 0);
  for (std::size_t k = 1; k < M; ++k) bin(k, k, M - k);
  bin(M, 0, 0);
}

}  // namespace smc::detail
