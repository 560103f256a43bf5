#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <smc/designers/designers.h>
#include <smc/designers/terminal.h>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace smc {

namespace {

using Eigen::Index;

std::string kind_name(TerminalKind kind) {
  return kind == TerminalKind::kTerminal ? "terminal" : "nonsingular_terminal";
}

int positive_integer(const ParameterSet& p, const std::string& component, const std::string& name) {
  const double v = p.scalar(name);
  if (!(v >= 1.0 && v <= 1e6 && v == std::floor(v))) {
    throw ParameterError(
        component, name,
        "must be a positive integer up to 1000000 (Feng et al. take p and q odd), got " +
            format_number(v, 17));
  }
  return static_cast<int>(v);
}

// The states B does not act on: the default positions.
std::vector<std::string> unactuated_states(const LinearModel& model) {
  std::vector<std::string> names;
  for (Index i = 0; i < model.num_states(); ++i) {
    if (model.B.row(i).cwiseAbs().maxCoeff() == 0.0) names.push_back(model.state_names[i]);
  }
  return names;
}

Eigen::MatrixXd position_rows(const std::vector<std::string>& positions, const LinearModel& model,
                              const std::string& component, bool by_default) {
  const Index m = model.num_inputs();
  if (static_cast<Index>(positions.size()) != m) {
    const std::string got =
        by_default ? "the default, the states the inputs do not act on, gives " +
                         std::to_string(positions.size()) + " [" + join(positions) + "]"
                   : "got " + std::to_string(positions.size());
    throw ParameterError(component, "positions",
                         "needs one position state per input (" + std::to_string(m) + "); " + got +
                             ": name, among [" + join(model.state_names) +
                             "], the states whose second derivative the inputs drive");
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, model.num_states());
  for (Index i = 0; i < m; ++i) {
    const std::string& name = positions[static_cast<std::size_t>(i)];
    const auto at = position_of(model.state_names, name);
    if (!at) {
      throw ParameterError(component, "positions",
                           "'" + name + "' is not a state of the plant" +
                               did_you_mean(name, model.state_names) + "; the states are [" +
                               join(model.state_names) + "]");
    }
    const Index j = static_cast<Index>(*at);
    if ((H.col(j).array() != 0.0).any()) {
      throw ParameterError(component, "positions", "'" + name + "' is given twice");
    }
    H(i, j) = 1.0;
  }
  return H;
}

// H B = 0 and H A B invertible: every position has relative degree two.
void check_relative_degree(const TerminalSurface& s, const Eigen::MatrixXd& A,
                           const Eigen::MatrixXd& B, const std::string& component) {
  const double scale = std::max(1.0, B.cwiseAbs().maxCoeff());
  const Eigen::MatrixXd HB = s.H * B;
  for (Index i = 0; i < HB.rows(); ++i) {
    if (HB.row(i).cwiseAbs().maxCoeff() > 1e-12 * scale) {
      throw ParameterError(component, "positions",
                           "'" + s.positions[static_cast<std::size_t>(i)] +
                               "' is driven by the inputs directly (relative degree one); a "
                               "terminal surface needs positions whose second derivative they "
                               "drive");
    }
  }
  const Eigen::MatrixXd D = s.H * A * B;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(D);
  lu.setThreshold(1e-10);
  if (!lu.isInvertible()) {
    throw ParameterError(component, "positions",
                         "[" + join(s.positions, ", ") +
                             "]: H A B is singular, so the inputs do not drive every position's "
                             "second derivative independently (a relative degree above two, or "
                             "two positions on one input)");
  }
}

}  // namespace

std::string TerminalDesigner::name() const {
  return kind_name(surface_.kind);
}

Surface TerminalDesigner::design(const linalg::RegularForm& rf) const {
  const Index n = rf.n(), m = rf.m();
  // The model of rf in the plant's coordinates: A = Tᵀ A_q T, B = Tᵀ [0; B2].
  Eigen::MatrixXd Aq(n, n);
  Aq << rf.A11, rf.A12, rf.A21, rf.A22;
  const Eigen::MatrixXd A = rf.T.transpose() * Aq * rf.T;
  const Eigen::MatrixXd B = rf.T.transpose().rightCols(m) * rf.B2;
  if (surface_.H.rows() != m || surface_.H.cols() != n) {
    throw InvalidArgument(name() + ": designed for " + std::to_string(surface_.H.cols()) +
                          " states and " + std::to_string(surface_.H.rows()) +
                          " inputs, given a plant of " + std::to_string(n) + " and " +
                          std::to_string(m));
  }
  check_relative_degree(surface_, A, B, name());
  // G_lin = H A + diag(β) H, normalized: G_lin Tᵀ = [X Y], G = Y⁻¹ G_lin = [K I] T.
  const Eigen::MatrixXd GT =
      (surface_.H * A + surface_.beta.asDiagonal() * surface_.H) * rf.T.transpose();
  const Eigen::MatrixXd K = GT.rightCols(m).fullPivLu().solve(GT.leftCols(n - m));
  Surface surface = make_surface(name(), rf, K);
  surface.terminal = surface_;
  surface.diagnostics.emplace_back("zero_dynamics", static_cast<double>(n - 2 * m));
  if (!(surface.sliding_poles.real().maxCoeff() < 0.0)) {
    throw DesignError(DesignError::Stage::kSurface,
                      name() + ": the sliding poles of v + beta e = 0 are " +
                          format_complex_list(surface.sliding_poles) + "; besides -beta, the " +
                          std::to_string(n - 2 * m) + " poles of the positions' zero dynamics [" +
                          join(surface_.positions, ", ") +
                          "] must be stable: choose other positions, or another designer");
  }
  return surface;
}

bool is_terminal_designer(const std::string& designer) {
  return designer == kind_name(TerminalKind::kTerminal) ||
         designer == kind_name(TerminalKind::kNonsingular);
}

std::vector<ParameterSpec> terminal_parameter_specs() {
  return {{"beta",
           ParameterKind::kVector,
           "per channel, > 0: the surface's gain (a number for every channel)",
           "",
           ParameterValue(1.0),
           {ParameterKind::kScalar}},
          {"p", ParameterKind::kScalar, "exponent numerator (positive integer)", "",
           ParameterValue(5.0)},
          {"q", ParameterKind::kScalar, "exponent denominator (positive integer)", "",
           ParameterValue(3.0)},
          {"positions",
           ParameterKind::kStrings,
           "the m position states, one per input, of relative degree two; default: the states "
           "the inputs do not act on",
           "",
           std::nullopt,
           {},
           true}};
}

std::unique_ptr<SurfaceDesigner> make_terminal_designer(TerminalKind kind, const ParameterSet& p,
                                                        const LinearModel& model) {
  const std::string component = kind_name(kind);
  const Index m = model.num_inputs();
  TerminalSurface s;
  s.kind = kind;
  s.beta = per_channel(p, component, "beta", m);
  check_positive(s.beta, component, "beta");
  const std::string bad = magnitude_refusal(ParameterValue(Eigen::VectorXd(s.beta)));
  if (!bad.empty()) throw ParameterError(component, "beta", bad);
  s.p = positive_integer(p, component, "p");
  s.q = positive_integer(p, component, "q");
  const double a = s.exponent();
  if (kind == TerminalKind::kTerminal && !(a > 0.5 && a < 1.0)) {
    throw ParameterError(component, "q",
                         "q/p = " + format_number(a) +
                             " must lie in (1/2, 1): below 1/2 the control is unbounded on the "
                             "surface itself, at 1 the surface is linear (e.g. p = 5, q = 3)");
  }
  if (kind == TerminalKind::kNonsingular && !(a > 1.0 && a < 2.0)) {
    throw ParameterError(component, "p",
                         "p/q = " + format_number(a) +
                             " must lie in (1, 2): at 1 the surface is linear, from 2 on the "
                             "control is no longer continuous in v (e.g. p = 5, q = 3)");
  }
  const bool by_default = !p.has("positions");
  s.positions = by_default ? unactuated_states(model) : p.strings("positions");
  s.H = position_rows(s.positions, model, component, by_default);
  check_relative_degree(s, model.A, model.B, component);
  return std::make_unique<TerminalDesigner>(std::move(s));
}

namespace designer {

const DesignerComponent& terminal_component() {
  static const DesignerComponent c{
      {"terminal",
       "terminal surface s = v + beta sig(e)^(q/p) on second-order channels (Feng, Yu & Man "
       "2002): finite-time convergence, a control singular at e = 0",
       terminal_parameter_specs(), ParameterSet{}},
      [](const ParameterSet& p, const LinearModel& model) {
        return make_terminal_designer(TerminalKind::kTerminal, p, model);
      }};
  return c;
}

}  // namespace designer

}  // namespace smc
