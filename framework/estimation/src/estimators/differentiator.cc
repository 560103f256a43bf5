// The differentiator estimator: Levant's differentiator on every output, and the state as the
// least-squares solution of the stacked output derivatives.
//
// With the input held over each sample (ZOH) on the linear model in deviations, ỹ_j = C_j x̃
// and ỹ_j^(i) = C_j A^i x̃ + C_j A^(i−1) B ũ for i ≥ 1 (the derivatives of ũ vanish between
// samples). Output j runs a differentiator of order k_j whose z_0..z_{k_j} estimate
// y_j..y_j^(k_j); stacking the rows gives O x̃ = z − d − G ũ (d: C_j x_op in the rows i = 0), and
// x̂ = x_op + O⁺ (z − d − G ũ) with the pseudo-inverse O⁺ computed once.
#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/component.h>
#include <smc/core/estimator.h>
#include <smc/estimation/differentiator.h>
#include <smc/linalg/pinv.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace smc {

namespace {

constexpr const char* kName = "differentiator";

// A number or one per output, as a vector of q entries.
Eigen::VectorXd per_output(const ParameterSet& p, const std::string& name, Eigen::Index q) {
  const ParameterValue& value = p.at(name);
  if (const double* d = std::get_if<double>(&value)) return Eigen::VectorXd::Constant(q, *d);
  const Eigen::VectorXd* v = std::get_if<Eigen::VectorXd>(&value);
  if (v == nullptr || v->size() != q) {
    throw ParameterError(kName, name,
                         "must be a number or " + std::to_string(q) +
                             " numbers (one per output); got " + describe(value));
  }
  return *v;
}

class DifferentiatorEstimator final : public Estimator {
 public:
  DifferentiatorEstimator(const EstimatorContext& c, const std::vector<int>& orders,
                          const std::vector<int>& filter_orders, const Eigen::VectorXd& L,
                          DifferentiatorMethod method)
      : n_(c.model.A.rows()),
        m_(c.model.B.cols()),
        q_(c.C.rows()),
        orders_(orders),
        filter_orders_(filter_orders),
        L_(L) {
    Eigen::Index rows = 0;
    for (int k : orders_) rows += k + 1;
    Eigen::MatrixXd O(rows, n_);
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(rows, m_);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(rows);
    Eigen::Index r = 0;
    for (Eigen::Index j = 0; j < q_; ++j) {
      Eigen::RowVectorXd row = c.C.row(j);
      d(r) = row.dot(c.x_op);
      for (int i = 0; i <= orders_[static_cast<std::size_t>(j)]; ++i, ++r) {
        if (i >= 1) G.row(r) = row * c.model.B;  // row = C_j A^(i−1) here
        if (i >= 1) row = row * c.model.A;
        O.row(r) = row;
      }
    }
    const Eigen::Index rank = linalg::rank(O);
    if (rank < n_) {
      std::string list;
      for (std::size_t j = 0; j < orders_.size(); ++j) {
        list += (j ? ", " : "") + std::to_string(orders_[j]);
      }
      throw DesignError(DesignError::Stage::kEstimator,
                        std::string(kName) + ": the outputs and their derivatives up to the " +
                            "orders [" + list + "] give observability rows of rank " +
                            std::to_string(rank) + " < n = " + std::to_string(n_) +
                            ": the state cannot be rebuilt; raise the orders (up to 5) or " +
                            "measure more outputs");
    }
    P_ = linalg::pinv(O);
    Mu_ = P_ * G;
    c0_ = c.x_op - P_ * d + Mu_ * c.u_op;
    O_ = O;
    G_ = G;
    x_op_ = c.x_op;
    u_op_ = c.u_op;
    stacked_ = Eigen::VectorXd::Zero(rows);
    scratch_ = Eigen::VectorXd::Zero(LevantDifferentiator::kMaxOrder + 1);
    start_ = Eigen::VectorXd::Zero(rows);
    du_ = Eigen::VectorXd::Zero(m_);
    for (Eigen::Index j = 0; j < q_; ++j) {
      diffs_.emplace_back(orders_[static_cast<std::size_t>(j)], L_(j), method,
                          filter_orders_[static_cast<std::size_t>(j)]);
    }
    reset(c.x_op);
  }

  Eigen::Index num_states() const override { return n_; }
  Eigen::Index num_inputs() const override { return m_; }
  Eigen::Index num_outputs() const override { return q_; }

  std::string describe() const override {
    std::string orders;
    std::string filters;
    std::string bounds;
    bool filtering = false;
    for (Eigen::Index j = 0; j < q_; ++j) {
      const std::size_t u = static_cast<std::size_t>(j);
      orders += (j ? ", " : "") + std::to_string(orders_[u]);
      filters += (j ? ", " : "") + std::to_string(filter_orders_[u]);
      bounds += (j ? ", " : "") + format_number(L_(j));
      filtering = filtering || filter_orders_[u] > 0;
    }
    return std::string("Levant differentiators (") + to_string(diffs_.front().method()) +
           ") of orders [" + orders + "]" +
           (filtering ? " filtering of orders [" + filters + "]" : std::string()) + " with L [" +
           bounds + "], state by least squares on the output derivatives";
  }

  CodeModel code_model() const override {
    return CodeModel::refused(kName, std::string("the ") + kName +
                                         " estimator is not generated yet: generate luenberger "
                                         "or kalman");
  }

  void reset(const Eigen::Ref<const Eigen::VectorXd>& x0) override {
    x0_tilde_ = x0 - x_op_;
    first_ = true;
    elapsed_ = 0.0;
  }

  void sample(const Eigen::Ref<const Eigen::VectorXd>& y, bool fresh,
              const Eigen::Ref<const Eigen::VectorXd>& u, double Ts,
              Eigen::Ref<Eigen::VectorXd> x_hat, Eigen::Ref<Eigen::VectorXd>) override {
    if (first_) {
      // Start every differentiator from the measured output and the derivatives the model
      // predicts from x̂(0): z = O x̃(0) + G ũ, with z_0 replaced by y_j.
      start_.noalias() = O_ * x0_tilde_;
      du_ = u - u_op_;
      start_.noalias() += G_ * du_;
      Eigen::Index r = 0;
      for (Eigen::Index j = 0; j < q_; ++j) {
        const int k = orders_[static_cast<std::size_t>(j)];
        start_(r) = y(j);
        diffs_[static_cast<std::size_t>(j)].reset(start_.segment(r, k + 1));
        stacked_.segment(r, k + 1) = start_.segment(r, k + 1);
        r += k + 1;
      }
      first_ = false;
    } else {
      elapsed_ += Ts;
      Eigen::Index r = 0;
      for (Eigen::Index j = 0; j < q_; ++j) {
        LevantDifferentiator& d = diffs_[static_cast<std::size_t>(j)];
        const int k = d.order();
        if (fresh) {
          d.step(y(j), elapsed_);
          stacked_.segment(r, k + 1) = d.estimate();
        } else {
          auto out = scratch_.head(k + 1);
          d.predict(elapsed_, out);
          stacked_.segment(r, k + 1) = out;
        }
        r += k + 1;
      }
      if (fresh) elapsed_ = 0.0;
    }
    x_hat = c0_;
    x_hat.noalias() += P_ * stacked_;
    x_hat.noalias() -= Mu_ * u;
  }

 private:
  Eigen::Index n_, m_, q_;
  std::vector<int> orders_;
  std::vector<int> filter_orders_;  // n_f per output, 0: no filter
  Eigen::VectorXd L_;
  std::vector<LevantDifferentiator> diffs_;
  Eigen::MatrixXd P_, Mu_, O_, G_;
  Eigen::VectorXd c0_, x_op_, u_op_, x0_tilde_, stacked_, scratch_, start_, du_;
  bool first_ = true;
  double elapsed_ = 0.0;
};

// The smallest orders whose observability rows reach the largest rank: Luenberger's order of
// the rows (C_1, ..., C_q, C_1 A, ..., C_q A, ...), keeping an output while its new row adds
// rank. k_j = (rows kept for output j) − 1, at least 1 (the differentiator's lowest order).
std::vector<int> default_orders(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C) {
  const Eigen::Index n = A.rows();
  const Eigen::Index q = C.rows();
  std::vector<int> kept(static_cast<std::size_t>(q), 0);
  std::vector<bool> active(static_cast<std::size_t>(q), true);
  Eigen::MatrixXd rows(0, n);
  Eigen::MatrixXd power = C;  // C A^i
  for (Eigen::Index i = 0; i < n && rows.rows() < n; ++i) {
    for (Eigen::Index j = 0; j < q && rows.rows() < n; ++j) {
      if (!active[static_cast<std::size_t>(j)]) continue;
      Eigen::MatrixXd next(rows.rows() + 1, n);
      next << rows, power.row(j);
      if (linalg::rank(next) > rows.rows()) {
        rows = next;
        ++kept[static_cast<std::size_t>(j)];
      } else {
        active[static_cast<std::size_t>(j)] = false;
      }
    }
    power = power * A;
  }
  std::vector<int> orders;
  for (int k : kept) orders.push_back(std::max(1, k - 1));
  return orders;
}

std::unique_ptr<Estimator> make_differentiator(const ParameterSet& p, const EstimatorContext& c) {
  const Eigen::Index n = c.model.A.rows();
  if (c.model.A.cols() != n || c.model.B.rows() != n || c.C.cols() != n || c.C.rows() < 1 ||
      c.x_op.size() != n || c.u_op.size() != c.model.B.cols()) {
    throw InvalidArgument(std::string(kName) +
                          ": the context's sizes disagree: A must be n×n, B n×m, C q×n with "
                          "q ≥ 1, x_op of n and u_op of m entries");
  }
  const Eigen::Index q = c.C.rows();
  const Eigen::VectorXd L = per_output(p, "L", q);
  check_positive(L, kName, "L");
  std::vector<int> orders;
  if (p.has("order")) {
    const Eigen::VectorXd k = per_output(p, "order", q);
    for (Eigen::Index j = 0; j < q; ++j) {
      if (!(k(j) >= 1 && k(j) <= LevantDifferentiator::kMaxOrder) || k(j) != std::round(k(j))) {
        throw ParameterError(kName, "order",
                             "must be an integer in 1..5 (the orders of Levant's differentiator) "
                             "for every output, got " +
                                 format_number(k(j)) +
                                 (q > 1 ? " for output " + std::to_string(j + 1) : ""));
      }
      orders.push_back(static_cast<int>(k(j)));
    }
  } else {
    orders = default_orders(c.model.A, c.C);
    for (std::size_t j = 0; j < orders.size(); ++j) {
      if (orders[j] > LevantDifferentiator::kMaxOrder) {
        throw DesignError(DesignError::Stage::kEstimator,
                          std::string(kName) + ": output " + std::to_string(j + 1) +
                              " needs a differentiator of order " + std::to_string(orders[j]) +
                              " to rebuild the state, above Levant's 5; measure more outputs");
      }
    }
  }
  // The filtering orders n_f (Levant & Livne 2020), 0 by default: k_j + n_f ≤ 7.
  std::vector<int> filter_orders(static_cast<std::size_t>(q), 0);
  if (p.has("filter_order")) {
    const Eigen::VectorXd nf = per_output(p, "filter_order", q);
    for (Eigen::Index j = 0; j < q; ++j) {
      const int k = orders[static_cast<std::size_t>(j)];
      const int limit = LevantDifferentiator::kMaxTotalOrder - k;
      if (!(nf(j) >= 0 && nf(j) <= limit) || nf(j) != std::round(nf(j))) {
        throw ParameterError(kName, "filter_order",
                             "must be an integer in 0.." + std::to_string(limit) +
                                 " (order + filter order at most 7, the orders of Levant & "
                                 "Livne's filtering differentiator gains; order " +
                                 std::to_string(k) + ")" +
                                 (q > 1 ? " for output " + std::to_string(j + 1) : "") + ", got " +
                                 format_number(nf(j)));
      }
      filter_orders[static_cast<std::size_t>(j)] = static_cast<int>(nf(j));
    }
  }
  const std::vector<std::string>& names = p.strings("method");
  if (names.size() != 1) {
    throw ParameterError(kName, "method",
                         "must be one of explicit, implicit, implicit_euler, got " +
                             std::to_string(names.size()) + " names");
  }
  DifferentiatorMethod method;
  try {
    method = differentiator_method(names.front());
  } catch (const InvalidArgument&) {
    throw ParameterError(
        kName, "method",
        "must be one of explicit, implicit, implicit_euler, got '" + names.front() + "'");
  }
  return std::make_unique<DifferentiatorEstimator>(c, orders, filter_orders, L, method);
}

}  // namespace

namespace estimator {

const EstimatorComponent& differentiator_component() {
  static const EstimatorComponent c{
      {kName,
       "Levant's robust exact differentiator on every output; the state by least squares on the "
       "output derivatives (ZOH model)",
       {{"L",
         ParameterKind::kVector,
         "bound of |y_j^(k_j+1)|, the (order+1)-th derivative of output j, > 0: one number, or "
         "one per output",
         "output unit/s^(order+1)",
         std::nullopt,
         {ParameterKind::kScalar}},
        {"order",
         ParameterKind::kVector,
         "differentiator order k_j, an integer in 1..5: one number, or one per output; default "
         "the smallest orders whose rows C_j A^i (i <= k_j) reach rank n",
         "",
         std::nullopt,
         {ParameterKind::kScalar},
         true},
        {"filter_order",
         ParameterKind::kVector,
         "filtering order n_f_j >= 0 of Levant & Livne's filtering differentiator (n_f_j "
         "integrals of the output error ahead of the differentiator: a large noise with a small "
         "local average is filtered out), an integer with k_j + n_f_j <= 7: one number, or one "
         "per output; default 0, the plain differentiator",
         "",
         std::nullopt,
         {ParameterKind::kScalar},
         true},
        {"method", ParameterKind::kStrings,
         "the discretization: explicit (Livne-Levant), implicit (Taylor, chatter-free sliding "
         "mode) or implicit_euler (backward Euler, first order in the period)",
         "", std::vector<std::string>{"explicit"}}},
       parameter_set({{"L", 2.0}})},
      [](const ParameterSet& p, const EstimatorContext& c) { return make_differentiator(p, c); }};
  return c;
}

}  // namespace estimator

}  // namespace smc
