#pragma once
// Internal to trim.cc: the plant's residual f(t, z), z = (x, u), over the unknowns of one
// search, its differences, one Levenberg-Marquardt search and the acceptance test.

#include <smc/core/plant.h>
#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace smc::trim_detail {

// f(t, z), counting evaluations and catching what the plant throws. While `track`, it keeps
// the point of the smallest max |f_i| seen.
class Evaluator {
 public:
  Evaluator(const Plant& plant, double t);

  // False when the plant throws or returns a non-finite value; f is then unspecified.
  bool operator()(const Eigen::VectorXd& z, Eigen::VectorXd& f);

  int count = 0;
  bool track = false;
  double best_norm = 0.0;
  Eigen::Index best_row = 0;
  std::optional<Eigen::VectorXd> best_z;
  int failures = 0;           // Trial points where the plant threw or was not finite.
  std::string first_failure;  // What went wrong at the first of them, and where.
  Eigen::VectorXd first_failure_z;

 private:
  bool reject(const Eigen::VectorXd& z, const std::string& what);

  const Plant& plant_;
  double t_;
  Eigen::Index n_;
};

// ∂g/∂v at v, g(v) evaluated by at(v, g): central differences with linearize()'s step
// ε^(1/3) · max(1, |v|), or one-sided from the side where g is defined (g(v) is then evaluated
// into g0 unless have_g0). False when neither side is, or the column is not finite.
template <typename At>
bool difference(At&& at, double v, Eigen::VectorXd& gp, Eigen::VectorXd& gm, Eigen::VectorXd& g0,
                bool& have_g0, Eigen::Ref<Eigen::VectorXd> out) {
  const double h = std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(v));
  const bool plus = at(v + h, gp);
  const bool minus = at(v - h, gm);
  if (plus && minus) {
    out = (gp - gm) / (2.0 * h);
  } else if (plus || minus) {
    if (!have_g0 && !(have_g0 = at(v, g0))) return false;
    out = plus ? Eigen::VectorXd((gp - g0) / h) : Eigen::VectorXd((g0 - gm) / h);
  } else {
    return false;
  }
  return out.allFinite();
}

// The unknowns w of one search and the point z they give. The coordinates `path` move along
// from + s (to − from): s is held at `s`, or is the last unknown when s_free.
struct Unknowns {
  Eigen::VectorXd base;            // z with every held value.
  std::vector<Eigen::Index> free;  // The coordinates of z solved for, in w's order.
  std::vector<Eigen::Index> path;
  Eigen::VectorXd from;
  Eigen::VectorXd to;
  double s = 1.0;
  bool s_free = false;

  Eigen::Index size() const { return static_cast<Eigen::Index>(free.size()) + (s_free ? 1 : 0); }
  void full(const Eigen::VectorXd& w, Eigen::VectorXd& z) const;  // z at w.
  Eigen::VectorXd unknowns(const Eigen::VectorXd& z) const;       // w at z (and s).
  double s_at(const Eigen::VectorXd& w) const { return s_free ? w(w.size() - 1) : s; }
};

// One Levenberg-Marquardt search (Eigen's MINPACK port) from w0 for g(w) = f(z(w)) = 0,
// unknowns.size() == the number of states; `factor` bounds the first step. Returns the last w.
Eigen::VectorXd search(Evaluator& evaluate, const Unknowns& unknowns, const Eigen::VectorXd& w0,
                       double factor, int max_evaluations);

// A point that passed the acceptance test: every |f_i| <= 1e-9 (1 + Σ_j |∂f_i/∂z_j| |z_j|).
struct Accepted {
  Eigen::VectorXd z;
  Eigen::VectorXd residual;
  double residual_norm = 0.0;
  double tolerance = 0.0;
  Eigen::MatrixXd jacobian;  // ∂f/∂z there (a column the plant cannot be differenced in: 0).
};
std::optional<Accepted> accept(Evaluator& evaluate, const Eigen::VectorXd& z);

}  // namespace smc::trim_detail
