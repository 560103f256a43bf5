/// @file linear.cc
/// Any linear time-invariant plant ẋ = A (x − x_op) + B (sat(u) − u_op), given by its matrices.
///
/// Parameters: `A` (n×n) and `B` (n×m) are required; `state_names` and `input_names` default
/// to x1..xn and u1..um; `input_min` and `input_max` (m entries each) saturate the inputs in
/// the truth model and default to unbounded. `x_op` (n entries) and `u_op` (m entries) are the
/// operating point, an equilibrium by construction (u_op must lie within the input limits), and
/// default to zeros; then the truth is ẋ = A x + B sat(u), computed exactly as before they
/// existed. The nominal model is (A, B) without saturation, the exact Jacobian at the operating
/// point. Before configuration the plant reports no states or inputs: its dimensions come from
/// A, B.

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <smc/plugin_api.h>

namespace {

// "1 state", "2 states" (the plant does not link smc's formatting).
template <typename Count>
std::string count_of(Count n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string size_of(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

// `given` if it is not empty, else prefix1..prefixN; checks the count and uniqueness.
std::vector<std::string> channel_names(const std::vector<std::string>& given, Eigen::Index count,
                                       const std::string& parameter, const std::string& prefix,
                                       const std::string& what) {
  if (given.empty()) {
    std::vector<std::string> names;
    for (Eigen::Index i = 1; i <= count; ++i) names.push_back(prefix + std::to_string(i));
    return names;
  }
  if (static_cast<Eigen::Index>(given.size()) != count) {
    throw smc::InvalidArgument(parameter + " has " + count_of(given.size(), "name", "names") +
                               " but the plant has " + count_of(count, what, what + "s") +
                               "; give one name per " + what + " or leave " + parameter + " out");
  }
  std::set<std::string> seen;
  for (const auto& name : given) {
    if (name.empty()) throw smc::InvalidArgument(parameter + " has an empty name");
    if (!seen.insert(name).second) {
      throw smc::InvalidArgument(parameter + " names '" + name + "' twice; names must be unique");
    }
  }
  return given;
}

// An input limit vector: empty means unbounded (`fill`), else one entry per input.
Eigen::VectorXd input_limit(const Eigen::VectorXd& given, Eigen::Index m,
                            const std::string& parameter, double fill) {
  if (given.size() == 0) return Eigen::VectorXd::Constant(m, fill);
  if (given.size() != m) {
    throw smc::InvalidArgument(parameter + " has " + count_of(given.size(), "entry", "entries") +
                               " but B has " + count_of(m, "column", "columns") +
                               " (inputs); give one limit per input or leave " + parameter +
                               " out");
  }
  return given;
}

// An operating-point vector: empty means zeros, else `count` entries.
Eigen::VectorXd operating_vector(const Eigen::VectorXd& given, Eigen::Index count,
                                 const std::string& parameter, const std::string& what) {
  if (given.size() == 0) return Eigen::VectorXd::Zero(count);
  if (given.size() != count) {
    throw smc::InvalidArgument(parameter + " has " + count_of(given.size(), "entry", "entries") +
                               " but the plant has " + count_of(count, what, what + "s") +
                               "; give one entry per " + what + " or leave " + parameter +
                               " out (zeros)");
  }
  for (Eigen::Index i = 0; i < count; ++i) {
    if (!std::isfinite(given(i))) {
      throw smc::InvalidArgument(parameter + " entry " + std::to_string(i + 1) +
                                 " is not finite; give finite numbers");
    }
  }
  return given;
}

class Linear final : public smc::Plant {
 protected:
  smc::PlantInfo do_info() const override {
    smc::PlantInfo info;
    info.name = "linear";
    info.version = "1.0.0";
    info.description =
        "Linear time-invariant plant dx/dt = A (x - x_op) + B (sat(u) - u_op) from parameters";
    info.state_names = state_names_;
    info.input_names = input_names_;
    info.input_min.assign(lower_.data(), lower_.data() + lower_.size());
    info.input_max.assign(upper_.data(), upper_.data() + upper_.size());
    info.linear_model_is_jacobian = true;  // A and B are the model.
    return info;
  }

  std::vector<smc::ParameterSpec> do_parameters() const override {
    using smc::ParameterKind;
    using Strings = std::vector<std::string>;
    return {
        {"A", ParameterKind::kMatrix, "State matrix (n x n), as rows", "", std::nullopt},
        {"B", ParameterKind::kMatrix, "Input matrix (n x m), as rows", "", std::nullopt},
        {"state_names", ParameterKind::kStrings, "One name per state; default x1..xn", "",
         smc::ParameterValue{Strings{}}},
        {"input_names", ParameterKind::kStrings, "One name per input; default u1..um", "",
         smc::ParameterValue{Strings{}}},
        {"input_min", ParameterKind::kVector,
         "Lower input limits (m entries) applied in the truth model only; default unbounded", "",
         smc::ParameterValue{Eigen::VectorXd()}},
        {"input_max", ParameterKind::kVector,
         "Upper input limits (m entries) applied in the truth model only; default unbounded", "",
         smc::ParameterValue{Eigen::VectorXd()}},
        {"x_op", ParameterKind::kVector,
         "Operating state (n entries): the truth is dx/dt = A (x - x_op) + B (sat(u) - u_op); "
         "default zeros",
         "", smc::ParameterValue{Eigen::VectorXd()}},
        {"u_op", ParameterKind::kVector,
         "Operating input (m entries), within the input limits; default zeros", "",
         smc::ParameterValue{Eigen::VectorXd()}},
    };
  }

  void do_configure(const smc::ParameterSet& p) override {
    const Eigen::MatrixXd& a = p.matrix("A");
    const Eigen::MatrixXd& b = p.matrix("B");
    if (a.rows() == 0 || a.rows() != a.cols()) {
      throw smc::InvalidArgument("A must be square and non-empty (n x n), got " + size_of(a));
    }
    const Eigen::Index n = a.rows();
    if (b.rows() != n || b.cols() == 0) {
      throw smc::InvalidArgument("B must have n = " + std::to_string(n) +
                                 " rows like A and at least one column, got " + size_of(b) +
                                 (b.rows() == 1 && b.cols() == n
                                      ? " (one row: for a single input write B as a column, "
                                        "[[b1], [b2], ...])"
                                      : ""));
    }
    const Eigen::Index m = b.cols();
    std::vector<std::string> states =
        channel_names(p.strings("state_names"), n, "state_names", "x", "state");
    std::vector<std::string> inputs =
        channel_names(p.strings("input_names"), m, "input_names", "u", "input");
    constexpr double kInf = std::numeric_limits<double>::infinity();
    Eigen::VectorXd lower = input_limit(p.vector("input_min"), m, "input_min", -kInf);
    Eigen::VectorXd upper = input_limit(p.vector("input_max"), m, "input_max", kInf);
    for (Eigen::Index j = 0; j < m; ++j) {
      if (!(lower(j) <= upper(j))) {
        throw smc::InvalidArgument("input '" + inputs[j] + "' has input_min " +
                                   std::to_string(lower(j)) + " above input_max " +
                                   std::to_string(upper(j)) + "; swap or fix the limits");
      }
    }
    Eigen::VectorXd x_op = operating_vector(p.vector("x_op"), n, "x_op", "state");
    Eigen::VectorXd u_op = operating_vector(p.vector("u_op"), m, "u_op", "input");
    for (Eigen::Index j = 0; j < m; ++j) {
      if (!(lower(j) <= u_op(j) && u_op(j) <= upper(j))) {
        throw smc::InvalidArgument(
            "u_op entry " + std::to_string(j + 1) + " (input '" + inputs[j] + "') is " +
            std::to_string(u_op(j)) + ", outside its limits [" + std::to_string(lower(j)) + ", " +
            std::to_string(upper(j)) +
            "], so the operating point is no equilibrium; give u_op within input_min and "
            "input_max");
      }
    }
    const bool offset = (x_op.array() != 0.0).any() || (u_op.array() != 0.0).any();
    // Commit only once everything is valid.
    a_ = a;
    b_ = b;
    state_names_ = std::move(states);
    input_names_ = std::move(inputs);
    lower_ = std::move(lower);
    upper_ = std::move(upper);
    x_op_ = std::move(x_op);
    u_op_ = std::move(u_op);
    offset_ = offset;
  }

  smc::OperatingPoint do_operating_point() const override { return {x_op_, u_op_}; }

  smc::LinearModel do_linear_model() const override {
    smc::LinearModel model;
    model.A = a_;
    model.B = b_;
    return model;
  }

  void do_derivatives(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    if (!offset_) {  // No operating point: exactly the arithmetic of A x + B sat(u).
      dx.noalias() = a_ * x;
      for (Eigen::Index j = 0; j < b_.cols(); ++j) {
        dx.noalias() += b_.col(j) * std::clamp(u(j), lower_(j), upper_(j));
      }
      return;
    }
    // Column by column, without a temporary: at (x_op, u_op) every term is exactly zero.
    dx.setZero();
    for (Eigen::Index i = 0; i < a_.cols(); ++i) dx.noalias() += a_.col(i) * (x(i) - x_op_(i));
    for (Eigen::Index j = 0; j < b_.cols(); ++j) {
      dx.noalias() += b_.col(j) * (std::clamp(u(j), lower_(j), upper_(j)) - u_op_(j));
    }
  }

 private:
  Eigen::MatrixXd a_;
  Eigen::MatrixXd b_;
  std::vector<std::string> state_names_;
  std::vector<std::string> input_names_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
  Eigen::VectorXd x_op_;
  Eigen::VectorXd u_op_;
  bool offset_ = false;  // x_op or u_op has a nonzero entry.
};

}  // namespace

SMC_REGISTER_PLANT(Linear)
