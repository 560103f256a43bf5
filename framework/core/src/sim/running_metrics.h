#pragma once
// The running sums of a run's per-instant metrics. Internal to the simulator.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace smc::detail {

/// The per-instant tracking, state and input metrics of a run, summed as it goes. Each family
/// is a set of plain arrays of the plant's sizes, updated in one pass an instant: the state
/// pass runs in packets and allocates nothing.
class RunningMetrics {
 public:
  // Tracking errors e = x(state) − r, one per reference, and the commands' own range.
  Eigen::VectorXd track_max, track_iae, track_ise, track_final, track_last;
  Eigen::VectorXd command_max, command_low, command_high;
  // The outputs y = x(state): their extremes, first and last values with the last command (for
  // the overshoot). The settling time comes from the record of |e| (record_error()).
  Eigen::VectorXd output_max, output_min, output_first, command_last;
  // |e_i| at every instant k, at error_record[i * error_stride + k] (set_error_record()).
  double* error_record = nullptr;
  long long error_stride = 0;
  // The states' deviations from the operating point, and their rates |Δx_i| / dt.
  Eigen::VectorXd state_max, state_iae, state_ise, state_final, state_last;
  Eigen::VectorXd rate_max, rate_final;
  // The inputs: instants at a limit, and the effort.
  Eigen::VectorXd sat_count, effort_l1, effort_sq;
  long long samples = 0;

  /// Zero sums for n states, m inputs and p references.
  void reset(Eigen::Index n, Eigen::Index m, Eigen::Index p) {
    const double inf = std::numeric_limits<double>::infinity();
    for (auto* v : {&track_max, &track_iae, &track_ise, &track_final, &track_last, &command_max}) {
      *v = Eigen::VectorXd::Zero(p);
    }
    command_low = Eigen::VectorXd::Constant(p, inf);
    command_high = Eigen::VectorXd::Constant(p, -inf);
    output_max = Eigen::VectorXd::Constant(p, -inf);
    output_min = Eigen::VectorXd::Constant(p, inf);
    output_first = Eigen::VectorXd::Zero(p);
    command_last = Eigen::VectorXd::Zero(p);
    for (auto* v :
         {&state_max, &state_iae, &state_ise, &state_final, &state_last, &rate_max, &rate_final}) {
      *v = Eigen::VectorXd::Zero(n);
    }
    for (auto* v : {&sat_count, &effort_l1, &effort_sq}) *v = Eigen::VectorXd::Zero(m);
    samples = 0;
  }

  /// Where |e_i| of instant k goes: record[i * stride + k] (room for every instant of the run).
  /// The settling time is read from it at the end, against the final band, which depends on the
  /// whole run's max |r| and max |e|.
  void set_error_record(double* record, long long stride) {
    error_record = record;
    error_stride = stride;
  }

  /// The last instant k < count with |e_i| > band, or −1 when there is none.
  long long last_outside(Eigen::Index i, long long count, double band) const {
    const double* e = error_record + i * error_stride;
    for (long long k = count; k-- > 0;) {
      if (e[k] > band) return k;
    }
    return -1;
  }

  /// The tracking error e_i = x(state_i) − r_i of each reference at instant k, with trapezoid
  /// weight w.
  void add_tracking(double w, bool in_final, long long k, const double* x,
                    const Eigen::Index* state, const double* r) {
    for (Eigen::Index i = 0; i < track_max.size(); ++i) {
      const double y = x[state[i]];
      const double e = y - r[i];
      if (k == 0) output_first(i) = y;
      output_max(i) = std::max(output_max(i), y);
      output_min(i) = std::min(output_min(i), y);
      command_last(i) = r[i];
      track_max(i) = std::max(track_max(i), std::abs(e));
      error_record[i * error_stride + k] = std::abs(e);
      track_iae(i) += w * std::abs(e);
      track_ise(i) += w * e * e;
      track_last(i) = e;
      command_max(i) = std::max(command_max(i), std::abs(r[i]));
      if (in_final) {
        track_final(i) = std::max(track_final(i), std::abs(e));
        command_low(i) = std::min(command_low(i), r[i]);
        command_high(i) = std::max(command_high(i), r[i]);
      }
    }
  }

  /// The states x (deviations from x_op) and their rates from x_previous over 1 / per_dt
  /// (per_dt = 0: no rate), with trapezoid weight w.
  void add_states(double w, bool in_final, double per_dt, const double* x, const double* x_previous,
                  const double* x_op) {
    if (in_final) {
      states<true>(w, per_dt, x, x_previous, x_op);
    } else {
      states<false>(w, per_dt, x, x_previous, x_op);
    }
  }

  /// The inputs u as commanded and as the plant applies them (`actual`, against [lower, upper]),
  /// with trapezoid weight w.
  void add_inputs(double w, const double* u, const double* actual, const double* lower,
                  const double* upper) {
    for (Eigen::Index j = 0; j < sat_count.size(); ++j) {
      const double uj = u[j];
      if (actual[j] <= lower[j] || actual[j] >= upper[j]) sat_count(j) += 1.0;
      effort_l1(j) += w * std::abs(uj);
      effort_sq(j) += w * (uj * uj);
    }
    ++samples;
  }

 private:
  // One pass over the states, the same operations per entry as the vector forms; the window's
  // maxima only when the instant is in it (Final), so the loop has no branch.
  template <bool Final>
  void states(double w, double per_dt, const double* __restrict x,
              const double* __restrict x_previous, const double* __restrict x_op) {
    double* __restrict s_max = state_max.data();
    double* __restrict s_iae = state_iae.data();
    double* __restrict s_ise = state_ise.data();
    double* __restrict s_final = state_final.data();
    double* __restrict s_last = state_last.data();
    double* __restrict r_max = rate_max.data();
    double* __restrict r_final = rate_final.data();
    for (Eigen::Index i = 0; i < state_max.size(); ++i) {
      const double xi = x[i] - x_op[i];
      const double a = std::abs(xi);
      const double rate = std::abs(x[i] - x_previous[i]) * per_dt;
      s_last[i] = xi;
      if constexpr (Final) {
        s_final[i] = std::max(s_final[i], a);
        r_final[i] = std::max(r_final[i], rate);
      }
      s_max[i] = std::max(s_max[i], a);
      r_max[i] = std::max(r_max[i], rate);
      s_iae[i] += w * a;
      s_ise[i] += w * (xi * xi);
    }
  }
};

}  // namespace smc::detail
