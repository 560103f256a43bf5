#include <smc/base/format.h>
#include <smc/core/gain_schedule.h>
#include <smc/linalg/real_schur.h>
#include <algorithm>
#include <limits>

namespace smc {

namespace {

bool is_diagonal(const Eigen::MatrixXd& M) {
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      if (i != j && M(i, j) != 0.0) return false;
  return true;
}

Eigen::Index count_real(const Eigen::VectorXcd& poles) {
  Eigen::Index real = 0;
  for (Eigen::Index i = 0; i < poles.size(); ++i)
    if (poles(i).imag() == 0.0) ++real;
  return real;
}

// True when matching each pole of `a` to its nearest unused pole of `b` (nearest pairs first)
// changes their order by real part: the poles cross between the two designs.
bool poles_cross(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  if (a.size() != b.size() || a.size() < 2) return false;
  const Eigen::Index n = a.size();
  struct Pair {
    double distance;
    Eigen::Index i, j;
  };
  std::vector<Pair> pairs;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) pairs.push_back({std::abs(a(i) - b(j)), i, j});
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const Pair& x, const Pair& y) { return x.distance < y.distance; });
  std::vector<Eigen::Index> match(static_cast<std::size_t>(n), -1);
  std::vector<bool> used(static_cast<std::size_t>(n), false);
  for (const Pair& p : pairs) {
    if (match[static_cast<std::size_t>(p.i)] >= 0 || used[static_cast<std::size_t>(p.j)]) continue;
    match[static_cast<std::size_t>(p.i)] = p.j;
    used[static_cast<std::size_t>(p.j)] = true;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < n; ++k) {
      const double before = a(i).real() - a(k).real();
      const double after = b(match[static_cast<std::size_t>(i)]).real() -
                           b(match[static_cast<std::size_t>(k)]).real();
      const double scale = 1e-9 * (std::abs(a(i)) + std::abs(a(k)));
      if ((before > scale && after < -scale) || (before < -scale && after > scale)) return true;
    }
  }
  return false;
}

double max_real_part(const Eigen::MatrixXd& M) {
  const Eigen::VectorXcd e = linalg::eigenvalues(M);
  double worst = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < e.size(); ++i) worst = std::max(worst, e(i).real());
  return worst;
}

}  // namespace

std::vector<Eigen::Index> normalize_surface_signs(Design& design) {
  Eigen::MatrixXd& G = design.surface.G;
  const Eigen::MatrixXd GB = G * design.model.B;
  const bool diagonal = is_diagonal(design.Phi);
  std::vector<Eigen::Index> left;
  for (Eigen::Index i = 0; i < G.rows(); ++i) {
    if (GB(i, i) > 0.0) continue;
    if (GB(i, i) == 0.0 || !diagonal) {
      left.push_back(i);
      continue;
    }
    G.row(i) *= -1.0;
    for (LawMatrix& term : design.law.matrices) {
      if (term.rows == TermAxis::kSliding && term.cols == TermAxis::kStates &&
          term.value.rows() == G.rows()) {
        term.value.row(i) *= -1.0;
      }
    }
  }
  return left;
}

std::vector<std::string> schedule_warnings(const std::vector<ScheduledDesign>& points,
                                           const std::string& variable) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const ScheduledDesign& a = points[k];
    const ScheduledDesign& b = points[k + 1];
    const std::string between = "between " + variable + " = " + format_number(a.sigma) + " and " +
                                format_number(b.sigma) + ": ";
    const Eigen::VectorXcd& pa = a.design.surface.sliding_poles;
    const Eigen::VectorXcd& pb = b.design.surface.sliding_poles;
    if (count_real(pa) != count_real(pb) || poles_cross(pa, pb)) {
      out.push_back(between + "the sliding poles cross (" + format_complex_list(pa) + " to " +
                    format_complex_list(pb) +
                    "); interpolated surfaces may not be what either design meant; add a "
                    "design point in between");
    }
    const Eigen::MatrixXd& Ga = a.design.surface.G;
    const Eigen::MatrixXd& Gb = b.design.surface.G;
    for (Eigen::Index i = 0; i < std::min(Ga.rows(), Gb.rows()); ++i) {
      if (Ga.cols() == Gb.cols() && Ga.row(i).dot(Gb.row(i)) < 0.0) {
        out.push_back(between + "row " + std::to_string(i + 1) +
                      " of G changes sign; the interpolated surface passes near zero there");
      }
    }
    const Eigen::MatrixXd L = 0.5 * (a.design.L + b.design.L);
    for (const ScheduledDesign* at : {&a, &b}) {
      const LinearModel& model = at->design.model;
      const double worst = max_real_part(model.A + model.B * L);
      if (!(worst < 0.0)) {
        out.push_back(between + "the gains halfway do not stabilize the model at " + variable +
                      " = " + format_number(at->sigma) + " (max Re eig(A + B L) = " +
                      format_number(worst) + "); add a design point in between");
      }
    }
  }
  return out;
}

}  // namespace smc
