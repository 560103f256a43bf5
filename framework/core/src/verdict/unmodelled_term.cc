#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <smc/core/unmodelled_term.h>
#include <smc/linalg/regular_form.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace smc {

namespace {

Eigen::Index column(const Trajectory& t, const std::string& name) {
  const auto i = position_of(t.columns, name);
  if (!i) throw InvalidArgument("the trajectory has no column '" + name + "'");
  return static_cast<Eigen::Index>(*i);
}

}  // namespace

std::optional<UnmodelledTerm> unmodelled_term(const LinearModel& model,
                                              const OperatingPoint& operating_point,
                                              const SimulationResult& result) {
  const Trajectory& trajectory = result.trajectory;
  const double window_start = result.metrics.final_window_start;
  const Eigen::Index n = model.num_states(), m = model.num_inputs();
  const auto sized = [](const Eigen::VectorXd& v, Eigen::Index size) {
    return v.size() == 0 ? Eigen::VectorXd::Zero(size) : v;
  };
  const Eigen::VectorXd x_op = sized(operating_point.x, n), u_op = sized(operating_point.u, m);
  if (x_op.size() != n || u_op.size() != m) {
    throw InvalidArgument("unmodelled_term: the operating point has " +
                          std::to_string(x_op.size()) + " states and " +
                          std::to_string(u_op.size()) + " inputs, the model " + std::to_string(n) +
                          " and " + std::to_string(m));
  }
  std::vector<Eigen::Index> xs(static_cast<std::size_t>(n)), us(static_cast<std::size_t>(m));
  for (Eigen::Index i = 0; i < n; ++i) {
    xs[static_cast<std::size_t>(i)] = column(trajectory, model.state_names[i]);
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    us[static_cast<std::size_t>(j)] = column(trajectory, "actual_" + model.input_names[j]);
  }
  const auto& data = trajectory.data;
  Eigen::Index first = 0;
  while (first < data.rows() && data(first, 0) < window_start) ++first;
  if (data.rows() - first < 2) return std::nullopt;
  const Eigen::Index last = data.rows() - 1;
  const double span = data(last, 0) - data(first, 0);
  if (!(span > 0.0)) return std::nullopt;

  const auto row_x = [&](Eigen::Index k) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v(i) = data(k, xs[static_cast<std::size_t>(i)]);
    return v;
  };
  // Trapezoid means of x − x_op and u − u_op over the window.
  Eigen::VectorXd x_mean = Eigen::VectorXd::Zero(n), u_mean = Eigen::VectorXd::Zero(m);
  for (Eigen::Index k = first; k < last; ++k) {
    const double w = 0.5 * (data(k + 1, 0) - data(k, 0)) / span;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index c = xs[static_cast<std::size_t>(i)];
      x_mean(i) += w * (data(k, c) + data(k + 1, c));
    }
    for (Eigen::Index j = 0; j < m; ++j) {
      const Eigen::Index c = us[static_cast<std::size_t>(j)];
      u_mean(j) += w * (data(k, c) + data(k + 1, c));
    }
  }
  x_mean -= x_op;
  u_mean -= u_op;

  UnmodelledTerm out;
  out.window = span;
  out.d = (row_x(last) - row_x(first)) / span - model.A * x_mean - model.B * u_mean;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& states = result.metrics.states;
    const auto state = std::find_if(states.begin(), states.end(), [&](const ErrorMetrics& e) {
      return e.name == model.state_names[i];
    });
    const double fastest = state != states.end() ? state->max_rate : 0.0;
    if (fastest > 0.0) {
      out.relative_size = std::max(out.relative_size, std::abs(out.d(i)) / fastest);
    } else if (out.d(i) != 0.0) {
      out.relative_size = std::numeric_limits<double>::infinity();
    }
  }
  const linalg::RegularForm rf = linalg::regular_form(model.A, model.B);
  const Eigen::VectorXd z = rf.T * out.d;
  Eigen::VectorXd z1 = z;
  z1.tail(m).setZero();
  out.unmatched = rf.T.transpose() * z1;
  out.input = -rf.B2.triangularView<Eigen::Upper>().solve(z.tail(m));
  const double norm = z.norm();
  out.unmatched_share = norm > 0.0 ? z.head(n - m).norm() / norm : 0.0;
  return out;
}

}  // namespace smc
