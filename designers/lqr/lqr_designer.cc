#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <smc/designers/designers.h>
#include <smc/designers/lqr.h>
#include <smc/linalg/care.h>
#include <smc/linalg/dare.h>
#include <smc/linalg/real_schur.h>
#include <Eigen/Cholesky>

namespace smc {

LqrDesigner::LqrDesigner(Eigen::MatrixXd Q) : Q_(std::move(Q)) {
  if (Q_.rows() != Q_.cols() || Q_.rows() == 0) {
    throw ParameterError("lqr", "Q",
                         "must be a square matrix, got " + std::to_string(Q_.rows()) + "x" +
                             std::to_string(Q_.cols()));
  }
  if (!Q_.allFinite()) throw ParameterError("lqr", "Q", "has NaN or infinite entries");
  if ((Q_ - Q_.transpose()).norm() > 1e-12 * std::max(1.0, Q_.norm())) {
    throw ParameterError("lqr", "Q", "must be symmetric; use (Q + Qᵀ)/2");
  }
  // Q is symmetric: its eigenvalues are real (smc's own Schur form; the rounding of a
  // symmetric input leaves imaginary parts at the 1e-16 level, ignored here).
  q_min_eigenvalue_ = linalg::eigenvalues(Q_).real().minCoeff();
  if (!(q_min_eigenvalue_ > 0.0) || Q_.llt().info() != Eigen::Success) {
    throw ParameterError("lqr", "Q",
                         "must be positive definite, but its smallest eigenvalue is " +
                             format_number(q_min_eigenvalue_) +
                             "; add a positive multiple of the identity");
  }
}

Eigen::MatrixXd LqrDesigner::regular_weight(const linalg::RegularForm& rf, double* scale) const {
  if (Q_.rows() != rf.n()) {
    throw ParameterError("lqr", "Q",
                         "is " + std::to_string(Q_.rows()) + "x" + std::to_string(Q_.cols()) +
                             " but the plant has " + plural(rf.n(), "state"));
  }
  // The surface does not change when Q is scaled (P scales with it, K = Q22⁻¹(Q21 + A12ᵀP)
  // does not): solve with Q / max|Q_ij| so that 1e-300·I and 1e300·I work as well as I.
  *scale = Q_.cwiseAbs().maxCoeff();
  // Eq. 11: weights in regular-form coordinates.
  return rf.T * (Q_ / *scale) * rf.T.transpose();
}

Surface LqrDesigner::design(const linalg::RegularForm& rf) const {
  const Eigen::Index n = rf.n();
  const Eigen::Index m = rf.m();
  const Eigen::Index r = n - m;
  double scale = 1.0;
  const Eigen::MatrixXd Qt = regular_weight(rf, &scale);
  const Eigen::MatrixXd Q11 = Qt.topLeftCorner(r, r);
  const Eigen::MatrixXd Q12 = Qt.topRightCorner(r, m);
  const Eigen::MatrixXd Q21 = Qt.bottomLeftCorner(m, r);
  Eigen::MatrixXd Q22 = Qt.bottomRightCorner(m, m);
  Q22 = 0.5 * (Q22 + Q22.transpose()).eval();
  const Eigen::LLT<Eigen::MatrixXd> q22(Q22);
  const Eigen::MatrixXd Q22inv_Q21 = q22.solve(Q21);
  Eigen::MatrixXd Qstar = Q11 - Q12 * Q22inv_Q21;
  Qstar = 0.5 * (Qstar + Qstar.transpose()).eval();
  const Eigen::MatrixXd Astar = rf.A11 - rf.A12 * Q22inv_Q21;
  // Eqs. 12-13.
  const linalg::CareSolution sol = linalg::care(Astar, rf.A12, Qstar, Q22);
  const Eigen::MatrixXd K = q22.solve(Q21 + rf.A12.transpose() * sol.X);
  // eig(A* − A12 Q22⁻¹ A12ᵀ P) = eig(A11 − A12 K): care() already computed the sliding poles.
  Surface surface = make_surface(name(), rf, K, sol.closed_loop_poles);
  surface.diagnostics.emplace_back("riccati_residual", sol.residual);
  surface.diagnostics.emplace_back("newton_steps", sol.newton_steps);
  surface.diagnostics.emplace_back("q_min_eigenvalue", q_min_eigenvalue_);
  surface.riccati_P = scale * sol.X;
  return surface;
}

Surface LqrDesigner::design_discrete(const linalg::RegularForm& rf, double /*T*/) const {
  const Eigen::Index m = rf.m();
  const Eigen::Index r = rf.n() - m;
  double scale = 1.0;
  const Eigen::MatrixXd Qt = regular_weight(rf, &scale);
  Eigen::MatrixXd Q11 = Qt.topLeftCorner(r, r), Q22 = Qt.bottomRightCorner(m, m);
  Q11 = 0.5 * (Q11 + Q11.transpose()).eval();
  Q22 = 0.5 * (Q22 + Q22.transpose()).eval();
  const linalg::DareSolution sol = linalg::dare(rf.A11, rf.A12, Q11, Q22, Qt.topRightCorner(r, m));
  Surface surface = make_surface(name(), rf, sol.K, sol.closed_loop_poles);
  surface.diagnostics.emplace_back("riccati_residual", sol.residual);
  surface.diagnostics.emplace_back("dare_iterations", sol.iterations);
  surface.diagnostics.emplace_back("q_min_eigenvalue", q_min_eigenvalue_);
  surface.riccati_P = scale * sol.X;
  return surface;
}

namespace {

// Q = "identity", a number q (q I), an n×n matrix, or diag = [..]; identity when neither.
Eigen::MatrixXd lqr_weight(const ParameterSet& p, const LinearModel& model) {
  const Eigen::Index n = model.num_states();
  if (p.has("Q") && p.has("diag")) {
    throw ParameterError("lqr", "diag", "give either Q or diag, not both");
  }
  if (p.has("diag")) {
    const ParameterValue& value = p.at("diag");
    const Eigen::VectorXd d = std::holds_alternative<double>(value)
                                  ? Eigen::VectorXd::Constant(1, std::get<double>(value))
                                  : p.vector("diag");
    if (d.size() != n) {
      throw ParameterError("lqr", "diag",
                           "must have " + plural(n, "entry") + " (one per state: " +
                               join(model.state_names) + "), got " + plural(d.size(), "entry"));
    }
    return d.asDiagonal();
  }
  if (!p.has("Q")) return Eigen::MatrixXd::Identity(n, n);
  const ParameterValue& q = p.at("Q");
  if (const auto* words = std::get_if<std::vector<std::string>>(&q)) {
    if (words->size() != 1 || words->front() != "identity") {
      throw ParameterError("lqr", "Q",
                           "the only named weight is \"identity\"; give a matrix, a number or "
                           "diag = [..]");
    }
    return Eigen::MatrixXd::Identity(n, n);
  }
  if (const double* scalar = std::get_if<double>(&q)) {
    return *scalar * Eigen::MatrixXd::Identity(n, n);
  }
  const Eigen::MatrixXd& Q = p.matrix("Q");
  if (n > 1 && Q.rows() == n && Q.cols() == 1) {
    throw ParameterError("lqr", "Q",
                         "must be " + std::to_string(n) + "x" + std::to_string(n) +
                             " (the plant has " + plural(n, "state") + "), got a list of " +
                             plural(n, "number") +
                             ": for a diagonal weight write diag = [...] instead of Q");
  }
  if (Q.rows() != n || Q.cols() != n) {
    throw ParameterError("lqr", "Q",
                         "must be " + std::to_string(n) + "x" + std::to_string(n) +
                             " (the plant has " + plural(n, "state") + "), got " +
                             std::to_string(Q.rows()) + "x" + std::to_string(Q.cols()));
  }
  return Q;
}

}  // namespace

namespace designer {

const DesignerComponent& lqr_component() {
  static const DesignerComponent c{
      {"lqr",
       "LQR sliding surface of the paper's Eqs. 10'-14 (Q = identity, a number, a matrix or "
       "diag)",
       {{"Q",
         ParameterKind::kMatrix,
         "state weight: \"identity\", a number q (q I) or an n×n symmetric positive definite "
         "matrix; identity when neither Q nor diag is given",
         "",
         std::nullopt,
         {ParameterKind::kScalar, ParameterKind::kStrings},
         true},
        {"diag",
         ParameterKind::kVector,
         "diagonal of Q, one entry per state",
         "",
         std::nullopt,
         {ParameterKind::kScalar},
         true}},
       ParameterSet{}},
      [](const ParameterSet& p, const LinearModel& model) -> std::unique_ptr<SurfaceDesigner> {
        const bool from_diag = p.has("diag");
        const Eigen::MatrixXd Q = lqr_weight(p, model);
        try {
          return std::make_unique<LqrDesigner>(Q);
        } catch (const ParameterError& e) {
          if (!from_diag) throw;
          throw ParameterError("lqr", "diag", e.detail());
        }
      }};
  return c;
}

}  // namespace designer

}  // namespace smc
