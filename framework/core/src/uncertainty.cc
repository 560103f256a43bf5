#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/uncertainty.h>
#include <smc/linalg/pinv.h>
#include <smc/linalg/svd.h>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace smc {

namespace {

double norm2(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return 0.0;
  return linalg::singular_values(M)(0);
}

std::string describe(const char* name, const MatchedSplit& s) {
  std::ostringstream msg;
  msg << name << " is not matched: ‖(I − B B⁺) " << name << "‖₂ = " << s.unmatched_norm << " ("
      << 100.0 * s.relative_unmatched << "% of ‖" << name
      << "‖₂) lies outside the range of B; ρ covers only the matched part, so sliding is not "
         "guaranteed against it";
  return msg.str();
}

}  // namespace

MatchedSplit match(const Eigen::MatrixXd& B, const Eigen::MatrixXd& Delta) {
  if (Delta.rows() != B.rows()) {
    throw InvalidArgument("a perturbation must have " + std::to_string(B.rows()) +
                          " rows like B, got " + std::to_string(Delta.rows()));
  }
  if (!B.allFinite() || !Delta.allFinite()) {
    throw InvalidArgument("a perturbation matrix has NaN or infinite entries");
  }
  MatchedSplit s;
  s.X = linalg::pinv(B) * Delta;
  s.norm = norm2(s.X);
  const Eigen::MatrixXd rest = Delta - B * s.X;
  s.unmatched_norm = norm2(rest);
  const double total = norm2(Delta);
  s.relative_unmatched = total > 0 ? s.unmatched_norm / total : 0.0;
  s.matched = s.relative_unmatched <= 1e-9;
  return s;
}

RhoBound rho_from_bounds(const Eigen::MatrixXd& B, const Eigen::MatrixXd& L,
                         const UncertaintyBounds& bounds) {
  const Eigen::Index n = B.rows();
  const Eigen::Index m = B.cols();
  if (L.rows() != m || L.cols() != n) {
    throw InvalidArgument("rho_from_bounds: L must be " + std::to_string(m) + "x" +
                          std::to_string(n));
  }
  for (const auto& [name, value] : {std::pair{"v_max", bounds.v_max}, {"w_max", bounds.w_max}}) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      throw ParameterError("uncertainty", name,
                           "must be a finite bound >= 0, got " + format_number(value));
    }
  }
  RhoBound r;
  const auto split = [&](const std::optional<Eigen::MatrixXd>& delta, Eigen::Index cols,
                         const char* name, MatchedSplit& out) {
    if (!delta) {
      out.X = Eigen::MatrixXd::Zero(m, cols < 0 ? 0 : cols);
      return;
    }
    if (cols >= 0 && delta->cols() != cols) {
      throw ParameterError("uncertainty", name,
                           "must be " + std::to_string(n) + "x" + std::to_string(cols) + ", got " +
                               std::to_string(delta->rows()) + "x" + std::to_string(delta->cols()));
    }
    out = match(B, *delta);
    if (!out.matched) {
      r.matched = false;
      r.notes.push_back(describe(name, out));
    }
  };
  split(bounds.delta_A, n, "delta_A", r.D);
  split(bounds.delta_B, m, "delta_B", r.E);
  split(bounds.C, -1, "C", r.F);

  const double nD = r.D.norm;
  const double nE = r.E.norm;
  const double nF = r.F.norm;
  const double nL = norm2(L);
  const double nEL = r.E.X.size() ? norm2(r.E.X * L) : 0.0;
  if (nE >= 1.0) {
    throw DesignError(DesignError::Stage::kUncertainty,
                      "the input uncertainty is too large: ‖E‖₂ = ‖B⁺ ΔB‖₂ = " + format_number(nE) +
                          " >= 1, so ΔB can cancel the control and no ρ suffices (Eq. 22 needs "
                          "1 − max‖E‖ > 0)");
  }
  const double gain = 1.0 / (1.0 - nE);
  const double rho_w = bounds.w_max;
  r.alpha = gain * ((2.0 * nD + nL + nEL) * rho_w + nF * bounds.v_max);
  r.beta = gain * (nD + nL);
  r.alpha_tight = gain * ((nD + nL) * rho_w + nF * bounds.v_max);
  r.beta_tight = gain * (nD + nEL);
  return r;
}

std::optional<double> rho_covers_up_to(double rho, double alpha, double beta) {
  if (rho < alpha) return std::nullopt;
  if (beta <= 0.0) return std::numeric_limits<double>::infinity();
  return (rho - alpha) / beta;
}

}  // namespace smc
