#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/designers/designers.h>
#include <smc/designers/eigenstructure.h>
#include <smc/designers/sliding_poles.h>
#include <smc/linalg/pinv.h>
#include <smc/linalg/svd.h>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <utility>

namespace smc {

namespace {

using Complex = std::complex<double>;
using Eigen::Index;

constexpr const char* kName = "eigenstructure";
constexpr double kIndependentTol = 1e-10;  // Relative σmin(V) below which V counts as singular.

// An orthonormal basis of the null space of the real c-column matrix M (rows ≤ c or not):
// the right singular vectors of M, padded with zero rows to be square, whose singular values
// are at most max(rows, cols)·ε·σmax.
Eigen::MatrixXd null_space(const Eigen::MatrixXd& M) {
  const Index c = M.cols();
  Eigen::MatrixXd square = Eigen::MatrixXd::Zero(std::max(M.rows(), c), c);
  square.topRows(M.rows()) = M;
  const linalg::Svd d = linalg::svd(square);
  const double smax = d.S.size() > 0 ? d.S(0) : 0.0;
  const double tol = static_cast<double>(square.rows()) * std::numeric_limits<double>::epsilon() *
                     std::max(smax, 1e-300);
  Index rank = 0;
  while (rank < d.S.size() && d.S(rank) > tol) ++rank;
  return d.V.rightCols(c - rank);
}

std::string column_name(Index j) {
  return "column " + std::to_string(j + 1);
}

// The assignment under way: the eigenstructure and its real form, whose columns are v (real
// pole) or Re v, Im v (complex pair), and likewise for w.
struct Assignment {
  Eigenstructure e;
  Eigen::MatrixXd Vr;
  Eigen::MatrixXd Wr;
};

// The regular form's blocks, the number of poles and the shape of the desired vectors.
void check_shapes(const linalg::RegularForm& rf, const Eigen::VectorXcd& poles,
                  const Eigen::MatrixXd& vectors) {
  designer::check_regular_form(rf, kName);
  designer::check_pole_count(poles, rf, kName);
  const Index r = poles.size();
  if (vectors.rows() != r || vectors.cols() != r) {
    throw ParameterError(kName, "vectors",
                         "must be (n - m)x(n - m) = " + std::to_string(r) + "x" +
                             std::to_string(r) +
                             " (one column of length n - m per sliding "
                             "pole, in the regular form's q1 coordinates), got " +
                             std::to_string(vectors.rows()) + "x" + std::to_string(vectors.cols()));
  }
}

// Column i for the real pole λ = poles(i): [λI − A11, A12] [v; w] = 0 with w = K v  ⇔
// (A11 − A12 K) v = λ v.
void assign_real_pole(const linalg::RegularForm& rf, const Eigen::MatrixXd& vectors, Index i,
                      Assignment& a) {
  const Index r = vectors.rows();
  const Index m = rf.m();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(r, r);
  Eigen::MatrixXd M(r, r + m);
  M << a.e.poles(i).real() * I - rf.A11, rf.A12;
  const Eigen::MatrixXd Z = null_space(M);
  const Eigen::MatrixXd Nv = Z.topRows(r);
  const Eigen::VectorXd c = linalg::pinv(Nv) * vectors.col(i);
  a.Vr.col(i) = Nv * c;
  a.Wr.col(i) = Z.bottomRows(m) * c;
  a.e.V.col(i) = a.Vr.col(i).cast<Complex>();
  a.e.W.col(i) = a.Wr.col(i).cast<Complex>();
  a.e.max_distance =
      std::max(a.e.max_distance, (a.Vr.col(i) - vectors.col(i)).norm() / vectors.col(i).norm());
}

// Columns i and i + 1 for the pair λ = poles(i) = re + j·im and its conjugate: with v = x + jy,
// w = u + jz, the real and imaginary parts of (λI − A11) v + A12 w = 0 on [x; y; u; z]. Its
// null space is the complex one made real, closed under j, so the real orthogonal projection of
// [Re v^d; Im v^d] is the complex one.
void assign_complex_pair(const linalg::RegularForm& rf, const Eigen::MatrixXd& vectors, Index i,
                         Assignment& a) {
  const Index r = vectors.rows();
  const Index m = rf.m();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(r, r);
  const double re = a.e.poles(i).real();
  const double im = a.e.poles(i).imag();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * r, 2 * (r + m));
  M.block(0, 0, r, r) = re * I - rf.A11;
  M.block(0, r, r, r) = -im * I;
  M.block(r, 0, r, r) = im * I;
  M.block(r, r, r, r) = re * I - rf.A11;
  M.block(0, 2 * r, r, m) = rf.A12;
  M.block(r, 2 * r + m, r, m) = rf.A12;
  const Eigen::MatrixXd Z = null_space(M);
  const Eigen::MatrixXd Nv = Z.topRows(2 * r);
  Eigen::VectorXd desired(2 * r);
  desired << vectors.col(i), vectors.col(i + 1);
  const Eigen::VectorXd c = linalg::pinv(Nv) * desired;
  const Eigen::VectorXd v = Nv * c;
  const Eigen::VectorXd w = Z.bottomRows(2 * m) * c;
  a.Vr.col(i) = v.head(r);
  a.Vr.col(i + 1) = v.tail(r);
  a.Wr.col(i) = w.head(m);
  a.Wr.col(i + 1) = w.tail(m);
  const Complex j(0.0, 1.0);
  a.e.V.col(i) = v.head(r).cast<Complex>() + j * v.tail(r).cast<Complex>();
  a.e.V.col(i + 1) = a.e.V.col(i).conjugate();
  a.e.W.col(i) = w.head(m).cast<Complex>() + j * w.tail(m).cast<Complex>();
  a.e.W.col(i + 1) = a.e.W.col(i).conjugate();
  a.e.max_distance = std::max(a.e.max_distance, (v - desired).norm() / desired.norm());
}

// K from K V = W, V real and invertible, once the assigned eigenvectors are checked independent.
Eigenstructure with_gain(Assignment a) {
  const Index r = a.Vr.cols();
  const Index m = a.Wr.rows();
  const Eigen::VectorXd sv = linalg::singular_values(a.Vr);
  if (r > 0 && !(sv(r - 1) > kIndependentTol * sv(0))) {
    throw ParameterError(
        kName, "vectors",
        "the assigned eigenvectors (the desired ones projected onto what the plant can "
        "achieve) are linearly dependent: sigma_min/sigma_max of V = " +
            format_number(sv(0) > 0.0 ? sv(r - 1) / sv(0) : 0.0) +
            "; give desired vectors whose projections are independent");
  }
  a.e.condition = r > 0 ? sv(0) / sv(r - 1) : 1.0;
  a.e.K = r > 0 ? Eigen::MatrixXd(a.Wr * a.Vr.inverse()) : Eigen::MatrixXd::Zero(m, 0);
  return std::move(a.e);
}

}  // namespace

EigenstructureDesigner::EigenstructureDesigner(Eigen::VectorXcd poles, Eigen::MatrixXd vectors)
    : poles_(std::move(poles)), vectors_(std::move(vectors)) {
  designer::check_finite_poles(poles_, kName);
  for (Index i = 0; i < poles_.size(); ++i) {
    const Complex p = poles_(i);
    designer::check_stable_pole(p, kName);
    if (p.imag() == 0.0) continue;
    if (i + 1 >= poles_.size() || poles_(i + 1) != std::conj(p)) {
      throw ParameterError(kName, "poles",
                           "pole " + format_complex(p) + " is not followed by its conjugate " +
                               format_complex(std::conj(p)) +
                               "; complex sliding poles come in adjacent conjugate pairs");
    }
    ++i;  // The conjugate partner.
  }
  if (!vectors_.allFinite()) throw ParameterError(kName, "vectors", "has NaN or infinite entries");
  if (vectors_.cols() != poles_.size()) {
    throw ParameterError(kName, "vectors",
                         "needs one column per sliding pole (" + std::to_string(poles_.size()) +
                             ", a complex pair taking two: Re and Im of its vector), got " +
                             std::to_string(vectors_.cols()));
  }
  for (Index j = 0; j < vectors_.cols(); ++j) {
    const bool pair_im = j > 0 && poles_(j).imag() != 0.0 &&
                         poles_(j) == std::conj(poles_(j - 1)) && poles_(j - 1).imag() != 0.0;
    if (pair_im) {
      // The Im column may be zero only if the Re column is not.
      if (vectors_.col(j).norm() == 0.0 && vectors_.col(j - 1).norm() == 0.0) {
        throw ParameterError(kName, "vectors",
                             column_name(j - 1) + " and " + column_name(j) +
                                 " (the pair's Re and Im) are both zero; an eigenvector is "
                                 "nonzero");
      }
    } else if (poles_(j).imag() == 0.0 && vectors_.col(j).norm() == 0.0) {
      throw ParameterError(kName, "vectors",
                           column_name(j) + " is zero; an eigenvector is nonzero");
    }
  }
}

Eigenstructure EigenstructureDesigner::assign(const linalg::RegularForm& rf) const {
  check_shapes(rf, poles_, vectors_);
  const Index r = poles_.size();
  const Index m = rf.m();
  Assignment a;
  a.e.poles = poles_;
  a.e.V = Eigen::MatrixXcd::Zero(r, r);
  a.e.W = Eigen::MatrixXcd::Zero(m, r);
  a.Vr = Eigen::MatrixXd::Zero(r, r);
  a.Wr = Eigen::MatrixXd::Zero(m, r);
  for (Index i = 0; i < r; ++i) {
    if (poles_(i).imag() == 0.0) {
      assign_real_pole(rf, vectors_, i, a);
    } else {
      assign_complex_pair(rf, vectors_, i, a);
      ++i;  // The conjugate partner.
    }
  }
  return with_gain(std::move(a));
}

Surface EigenstructureDesigner::design(const linalg::RegularForm& rf) const {
  const Eigenstructure e = assign(rf);
  Surface surface = make_surface(name(), rf, e.K);
  const Index r = e.poles.size();
  double pole_error = 0.0;
  double residual = 0.0;
  if (r > 0) {
    const Eigen::MatrixXcd F = (rf.A11 - rf.A12 * e.K).cast<Complex>();
    const double scale = std::max(1.0, F.norm());
    for (Index i = 0; i < r; ++i) {
      const Eigen::VectorXcd v = e.V.col(i);
      residual = std::max(residual, (F * v - e.poles(i) * v).norm() / (scale * v.norm()));
      double nearest = std::numeric_limits<double>::infinity();
      for (const Complex& p : surface.sliding_poles)
        nearest = std::min(nearest, std::abs(p - e.poles(i)));
      pole_error = std::max(pole_error, nearest / std::max(1.0, std::abs(e.poles(i))));
    }
  }
  surface.diagnostics = {{"max_pole_error", pole_error},
                         {"max_projection_distance", e.max_distance},
                         {"eigenvector_condition", e.condition},
                         {"max_eigen_residual", residual}};
  if (e.max_distance > 1e-8) {
    surface.notes.push_back(
        "some desired eigenvectors are not achievable; the nearest achievable ones were "
        "assigned (relative distance up to " +
        format_number(e.max_distance) + ")");
  }
  return surface;
}

namespace designer {

const DesignerComponent& eigenstructure_component() {
  static const DesignerComponent c{
      {kName,
       "Assigns the n - m sliding poles and the achievable eigenvectors nearest to desired ones "
       "(poles = [...], vectors = [[...], ...])",
       {poles_parameter(),
        {"vectors",
         ParameterKind::kMatrix,
         "(n - m)×(n - m) desired eigenvectors in the regular form's q1 coordinates, one column "
         "per pole in order; a pair [re, im] takes two columns, Re and Im of the vector for "
         "re + j·im",
         "",
         std::nullopt,
         {}}},
       parameter_set({{"poles", Eigen::VectorXd(Eigen::VectorXd::Constant(1, -2.0))},
                      {"vectors", Eigen::MatrixXd(Eigen::MatrixXd::Constant(1, 1, 1.0))}})},
      [](const ParameterSet& p, const LinearModel& model) -> std::unique_ptr<SurfaceDesigner> {
        const Eigen::Index want = model.num_states() - model.num_inputs();
        Eigen::VectorXcd poles = sliding_poles_of(p.complex_vector("poles"), want, kName);
        const Eigen::MatrixXd& vectors = p.matrix("vectors");
        if (vectors.rows() != want || vectors.cols() != want) {
          throw ParameterError(
              kName, "vectors",
              "must be (n - m)x(n - m) = " + std::to_string(want) + "x" + std::to_string(want) +
                  " (one column per sliding pole, a [re, im] pole taking "
                  "two), got " +
                  std::to_string(vectors.rows()) + "x" + std::to_string(vectors.cols()));
        }
        return std::make_unique<EigenstructureDesigner>(std::move(poles), vectors);
      }};
  return c;
}

}  // namespace designer

}  // namespace smc
