// Which of the wanted sliding poles the observer-form gain L places and which the state
// feedback K does, and a random L with given poles: the pole bookkeeping of the output-feedback
// construction (output_feedback_surface.cc).
#include <smc/base/error.h>
#include <smc/base/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "output_feedback_detail.h"

namespace smc::detail::output_feedback {

using Complex = std::complex<double>;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXcd;

constexpr const char* kName = "output_feedback";  // The designer its errors name.
constexpr double kPairTol = 1e-10;  // Relative: a pole is real, or two poles are conjugate.

double scale_of(Complex z) {
  return std::max(1.0, std::abs(z));
}

namespace {

bool is_real(Complex z) {
  return std::abs(z.imag()) <= kPairTol * scale_of(z);
}

}  // namespace

// The poles as items of one real pole or one conjugate pair, in the order given.
// @throws ParameterError for a complex pole without its conjugate.
std::vector<std::vector<Complex>> pole_items(const VectorXcd& poles) {
  std::vector<std::vector<Complex>> items;
  std::vector<bool> used(static_cast<std::size_t>(poles.size()), false);
  for (Index i = 0; i < poles.size(); ++i) {
    if (used[static_cast<std::size_t>(i)]) continue;
    used[static_cast<std::size_t>(i)] = true;
    if (is_real(poles(i))) {
      items.push_back({Complex(poles(i).real(), 0.0)});
      continue;
    }
    const Complex target = std::conj(poles(i));
    Index best = -1;
    for (Index j = i + 1; j < poles.size(); ++j) {
      if (used[static_cast<std::size_t>(j)] || is_real(poles(j))) continue;
      if (best < 0 || std::abs(poles(j) - target) < std::abs(poles(best) - target)) best = j;
    }
    if (best < 0 || std::abs(poles(best) - target) > kPairTol * scale_of(target)) {
      throw ParameterError(kName, "poles",
                           "pole " + format_complex(poles(i)) + " has no conjugate partner " +
                               format_complex(target) +
                               "; complex sliding poles must come in conjugate pairs");
    }
    used[static_cast<std::size_t>(best)] = true;
    items.push_back({poles(i), std::conj(poles(i))});
  }
  return items;
}

namespace {

// Whether `need` poles can be made of items [from, end): b reals and a pairs, 2a + b = need.
bool fillable(const std::vector<std::vector<Complex>>& items, std::size_t from, Index need) {
  Index reals = 0, pairs = 0;
  for (std::size_t i = from; i < items.size(); ++i) (items[i].size() == 1 ? reals : pairs) += 1;
  for (Index b = need % 2; b <= std::min(reals, need); b += 2) {
    if ((need - b) / 2 <= pairs) return true;
  }
  return false;
}

}  // namespace

// Splits the poles into the L block (`first` of them) and the K block: the earliest items that
// make a conjugate-closed set of `first` poles.
void split_poles(const VectorXcd& poles, Index first, VectorXcd* to_L, VectorXcd* to_K) {
  const std::vector<std::vector<Complex>> items = pole_items(poles);
  if (!fillable(items, 0, first)) {
    throw ParameterError(
        kName, "poles",
        "the construction places n - p - r = " + std::to_string(first) +
            " of the poles through L and the other " + std::to_string(poles.size() - first) +
            " through K, each block closed under conjugation, and " + list_text(poles) +
            " cannot be split so (a conjugate pair cannot be separated): give a real pole in "
            "place of a pair");
  }
  std::vector<Complex> a, b;
  Index need = first;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Index size = static_cast<Index>(items[i].size());
    if (size <= need && fillable(items, i + 1, need - size)) {
      a.insert(a.end(), items[i].begin(), items[i].end());
      need -= size;
    } else {
      b.insert(b.end(), items[i].begin(), items[i].end());
    }
  }
  *to_L = Eigen::Map<const VectorXcd>(a.data(), static_cast<Index>(a.size()));
  *to_K = Eigen::Map<const VectorXcd>(b.data(), static_cast<Index>(b.size()));
}

// Another L with eig(A22o + L A21o) = poles: on the dual pair (Ad, Bd) = (A22oᵀ, A21oᵀ), each
// eigenvector v of Ad − Bd Kd is drawn at random in its achievable subspace, the kernel of
// [Ad − λI, −Bd], and Kd = W V⁻¹ (Kd [Re v, Im v] = [Re w, Im w] for a pair). False when the
// draw gives dependent eigenvectors or misses the poles.
bool random_observer_gain(const MatrixXd& A22o, const MatrixXd& A21o, const VectorXcd& poles,
                          std::mt19937& gen, MatrixXd* L) {
  const Index a = A22o.rows(), q = A21o.rows();
  const Eigen::MatrixXcd Ad = A22o.transpose().cast<Complex>();
  const Eigen::MatrixXcd Bd = A21o.transpose().cast<Complex>();
  std::normal_distribution<double> g;
  MatrixXd V(a, a), Wm(q, a);
  Index col = 0;
  for (Index i = 0; i < poles.size() && col < a; ++i) {
    const Complex z = poles(i);
    if (!is_real(z) && z.imag() < 0.0) continue;  // Its partner (the first of the pair) did it.
    Eigen::MatrixXcd H(a, a + q);
    H << Ad - z * Eigen::MatrixXcd::Identity(a, a), -Bd;
    const Eigen::MatrixXcd kernel = Eigen::FullPivLU<Eigen::MatrixXcd>(H).kernel();
    Eigen::VectorXcd c(kernel.cols());
    for (Index k = 0; k < c.size(); ++k) {
      c(k) = is_real(z) ? Complex(g(gen), 0.0) : Complex(g(gen), g(gen));
    }
    Eigen::VectorXcd vw = kernel * c;
    if (is_real(z)) {
      // A real λ has a real kernel: rotate the vector to make it real.
      Index big = 0;
      vw.cwiseAbs().maxCoeff(&big);
      vw *= std::abs(vw(big)) / vw(big);
      V.col(col) = vw.head(a).real();
      Wm.col(col) = vw.tail(q).real();
      ++col;
    } else {
      if (col + 2 > a) return false;
      V.col(col) = vw.head(a).real(), V.col(col + 1) = vw.head(a).imag();
      Wm.col(col) = vw.tail(q).real(), Wm.col(col + 1) = vw.tail(q).imag();
      col += 2;
    }
  }
  if (col != a) return false;
  const Eigen::FullPivLU<MatrixXd> lu(V);
  if (lu.rank() < a || lu.rcond() < 1e-10) return false;
  const MatrixXd Kd = Wm * lu.inverse();
  *L = -Kd.transpose();
  const VectorXcd got = Eigen::EigenSolver<MatrixXd>(A22o + *L * A21o, false).eigenvalues();
  return match_error(poles, got) <= 1e-8;
}

}  // namespace smc::detail::output_feedback
