// The sliding-mode controller, unscheduled (one design point) or gain-scheduled.

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/controller.h>
#include <cmath>

#include "sim/controller_detail.h"
#include "sim/small_product.h"

namespace smc {

namespace {

// One design point's gains and offsets. Offsets are full vectors.
struct Point {
  Eigen::MatrixXd L, F, G, W, X_ss;
  Eigen::VectorXd x_op, u_op, r_op;
};

// The linear maps of a sample stacked into one: [s; L x̃ + F r̃] = K [x̃; r̃], with
// K = [G, −G X_ss; L, F] when the nonlinear term acts on the error e = x̃ − X_ss r̃ and
// K = [G, 0; L, F] when it acts on the state. One pass over x̃ and r̃ then serves both.
// K must have its size already; nothing is allocated (a schedule restacks at every sample).
void stack(const Point& g, bool on_error, Eigen::MatrixXd& K) {
  const Eigen::Index ns = g.G.rows(), m = g.L.rows(), n = g.G.cols(), p = g.F.cols();
  K.topLeftCorner(ns, n) = g.G;
  auto coupling = K.topRightCorner(ns, p);
  if (on_error && p > 0) {
    coupling.noalias() = g.G.lazyProduct(g.X_ss);
    coupling = -coupling;
  } else {
    coupling.setZero();
  }
  K.bottomLeftCorner(m, n) = g.L;
  K.bottomRightCorner(m, p) = g.F;
}

Eigen::VectorXd full(const Eigen::VectorXd& v, Eigen::Index size) {
  return v.size() == 0 ? Eigen::VectorXd::Zero(size) : v;
}

// out = (1 − w) a + w b, entry by entry: exactly a at w = 0 and exactly b at w = 1.
template <class M>
void blend(const M& a, const M& b, double w, M& out) {
  const double* pa = a.data();
  const double* pb = b.data();
  double* po = out.data();
  for (Eigen::Index i = 0; i < a.size(); ++i) po[i] = (1.0 - w) * pa[i] + w * pb[i];
}

class SlidingModeController final : public Controller {
 public:
  SlidingModeController(GainSchedule schedule, std::unique_ptr<ReachingLaw> law,
                        std::unique_ptr<Smoothing> smoothing, NonlinearOn on)
      : on_(on),
        by_reference_(schedule.on == ScheduleOn::kReference),
        state_(schedule.state),
        sigma_(std::move(schedule.sigma)),
        law_(std::move(law)),
        smoothing_(std::move(smoothing)),
        psi_(schedule.gains.front().G.rows()) {
    const SlidingModeGains& first = schedule.gains.front();
    n_ = first.G.cols();
    m_ = first.L.rows();
    p_ = first.F.cols();
    ns_ = first.G.rows();
    for (const SlidingModeGains& g : schedule.gains) {
      points_.push_back(
          {g.L, g.F, g.G, g.W, g.X_ss, full(g.x_op, n_), full(g.u_op, m_), full(g.r_op, p_)});
      has_x_op_ = has_x_op_ || detail::nonzero_or_empty(g.x_op).size() > 0;
      has_u_op_ = has_u_op_ || detail::nonzero_or_empty(g.u_op).size() > 0;
      has_r_op_ = has_r_op_ || detail::nonzero_or_empty(g.r_op).size() > 0;
    }
    gains_ = points_.front();
    K_.resize(ns_ + m_, n_ + p_);
    restack();
    xt_.resize(n_);
    rt_.resize(p_);
    y_.resize(ns_ + m_);
    wpsi_.resize(m_);
  }

  Eigen::Index num_states() const override { return n_; }
  Eigen::Index num_inputs() const override { return m_; }
  Eigen::Index num_commands() const override { return p_; }
  Eigen::Index num_sliding() const override { return ns_; }
  std::string describe() const override {
    std::string text = law_->name() + " reaching law, " + smoothing_->name() +
                       " smoothing, nonlinear term on " +
                       (on_ == NonlinearOn::kState ? "the state" : "the error");
    if (points_.size() > 1) {
      text += ", gains scheduled over " + std::to_string(points_.size()) + " design points";
    }
    return text;
  }

  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double Ts, Eigen::Ref<Eigen::VectorXd> u,
              Eigen::Ref<Eigen::VectorXd> s) override {
    const bool track = r.size() > 0;
    if (points_.size() > 1) schedule(by_reference_ ? (track ? r(0) : 0.0) : x(state_));
    const Point& g = gains_;
    const double* xt = x.data();  // x̃ = x − x_op
    if (has_x_op_) {
      detail::subtract(x.data(), g.x_op, xt_.data());
      xt = xt_.data();
    }
    const double* rt = r.data();  // r̃ = r − r_op
    if (track && has_r_op_) {
      detail::subtract(r.data(), g.r_op, rt_.data());
      rt = rt_.data();
    }
    // y = [s; L x̃ + F r̃], with s = G x̃ or G e, e = x̃ − X_ss r̃.
    double* y = y_.data();
    detail::multiply(K_, xt, n_, rt, track ? p_ : 0, y);
    for (Eigen::Index i = 0; i < ns_; ++i) s(i) = y[i];
    law_->psi(s, *smoothing_, psi_view_);
    double* wpsi = wpsi_.data();
    detail::multiply(g.W, psi_.data(), wpsi);
    for (Eigen::Index j = 0; j < m_; ++j) u(j) = y[ns_ + j] + wpsi[j];
    if (has_u_op_) u += g.u_op;
    law_->advance(s, *smoothing_, Ts);
  }

  void reset() override {
    law_->reset();
    gains_ = points_.front();
    restack();
  }

  // One point: the stack K and W as flown. A schedule: every point's gains, blended and
  // restacked per sample as schedule() does.
  CodeModel code_model() const override {
    CodeModel model;
    model.kind = "sliding_mode";
    model.add("on_error", on_ == NonlinearOn::kError ? 1.0 : 0.0);
    model.add("schedule_on_reference", by_reference_ ? 1.0 : 0.0);
    model.add("schedule_state", static_cast<double>(state_));
    model.add("sigma", Eigen::Map<const Eigen::VectorXd>(sigma_.data(),
                                                         static_cast<Eigen::Index>(sigma_.size())));
    Eigen::MatrixXd K(ns_ + m_, n_ + p_);
    stack(points_.front(), on_ == NonlinearOn::kError, K);
    model.add("K", K);
    for (std::size_t k = 0; k < points_.size(); ++k) {
      const std::string i = std::to_string(k);
      const Point& g = points_[k];
      model.add("L" + i, g.L).add("F" + i, g.F).add("G" + i, g.G).add("W" + i, g.W);
      model.add("X_ss" + i, g.X_ss).add("x_op" + i, g.x_op).add("u_op" + i, g.u_op);
      model.add("r_op" + i, g.r_op);
    }
    model.parts = {law_->code_model(), smc::code_model(*smoothing_)};
    return model;
  }

 private:
  // The gains at σ: interpolated between the two design points around it, held outside.
  void schedule(double sigma) {
    if (!std::isfinite(sigma)) return;  // Hold: the run ends as diverged anyway.
    const std::size_t last = points_.size() - 1;
    std::size_t k = 0;
    double w = 0.0;
    if (sigma >= sigma_[last]) {
      k = last;
    } else if (sigma > sigma_[0]) {
      while (sigma >= sigma_[k + 1]) ++k;
      w = (sigma - sigma_[k]) / (sigma_[k + 1] - sigma_[k]);
    }
    const Point& a = points_[k];
    if (w == 0.0) {
      copy(a);
      restack();
      return;
    }
    const Point& b = points_[k + 1];
    blend(a.L, b.L, w, gains_.L);
    blend(a.F, b.F, w, gains_.F);
    blend(a.G, b.G, w, gains_.G);
    blend(a.W, b.W, w, gains_.W);
    blend(a.X_ss, b.X_ss, w, gains_.X_ss);
    blend(a.x_op, b.x_op, w, gains_.x_op);
    blend(a.u_op, b.u_op, w, gains_.u_op);
    blend(a.r_op, b.r_op, w, gains_.r_op);
    restack();
  }

  void restack() { stack(gains_, on_ == NonlinearOn::kError, K_); }

  // gains_ = a without reallocating (same sizes).
  void copy(const Point& a) {
    gains_.L = a.L;
    gains_.F = a.F;
    gains_.G = a.G;
    gains_.W = a.W;
    gains_.X_ss = a.X_ss;
    gains_.x_op = a.x_op;
    gains_.u_op = a.u_op;
    gains_.r_op = a.r_op;
  }

  NonlinearOn on_;
  bool by_reference_;
  Eigen::Index state_;
  std::vector<double> sigma_;
  std::vector<Point> points_;
  Point gains_;  // The gains flown at this sample.
  std::unique_ptr<ReachingLaw> law_;
  std::unique_ptr<Smoothing> smoothing_;
  Eigen::Index n_ = 0, m_ = 0, p_ = 0, ns_ = 0;
  bool has_x_op_ = false, has_u_op_ = false, has_r_op_ = false;
  Eigen::MatrixXd K_;  // stack(gains_).
  Eigen::VectorXd xt_, rt_, y_, wpsi_;
  Eigen::VectorXd psi_;                         // Sized before psi_view_ binds to it.
  Eigen::Ref<Eigen::VectorXd> psi_view_{psi_};  // Bound once: a Ref built per call stalls.
};

void check(const SlidingModeGains& g, Eigen::Index m, Eigen::Index n, Eigen::Index p,
           NonlinearOn on) {
  detail::check_gain(g.G, m, n, "G");
  detail::check_gain(g.L, m, n, "L");
  detail::check_gain(g.F, m, p, "F");
  detail::check_gain(g.W, m, m, "W = (G B)^-1");
  if (on == NonlinearOn::kError && p > 0) detail::check_gain(g.X_ss, n, p, "X_ss");
  detail::check_offset(g.x_op, n, "x_op");
  detail::check_offset(g.u_op, m, "u_op");
  detail::check_offset(g.r_op, p, "r_op");
}

}  // namespace

std::unique_ptr<Controller> make_scheduled_controller(GainSchedule schedule,
                                                      std::unique_ptr<ReachingLaw> law,
                                                      std::unique_ptr<Smoothing> smoothing,
                                                      NonlinearOn on) {
  if (!law || !smoothing) throw InvalidArgument("controller: missing reaching law or smoothing");
  if (schedule.gains.empty() || schedule.gains.size() != schedule.sigma.size()) {
    throw InvalidArgument(
        "controller: a gain schedule needs one value of sigma per design "
        "point, and at least one point");
  }
  const SlidingModeGains& first = schedule.gains.front();
  const Eigen::Index m = first.G.rows();
  const Eigen::Index n = first.G.cols();
  const Eigen::Index p = first.F.cols();
  for (std::size_t k = 0; k < schedule.gains.size(); ++k) {
    check(schedule.gains[k], m, n, p, on);
    if (schedule.gains[k].X_ss.rows() != first.X_ss.rows() ||
        schedule.gains[k].X_ss.cols() != first.X_ss.cols()) {
      throw InvalidArgument("controller: every design point of a schedule needs X_ss of one size");
    }
    if (!std::isfinite(schedule.sigma[k]) ||
        (k > 0 && !(schedule.sigma[k] > schedule.sigma[k - 1]))) {
      throw InvalidArgument(
          "controller: the scheduling values must be finite and strictly "
          "increasing; point " +
          std::to_string(k + 1) + " is not");
    }
  }
  if (schedule.gains.size() > 1) {
    if (schedule.on == ScheduleOn::kState && (schedule.state < 0 || schedule.state >= n)) {
      throw InvalidArgument("controller: the scheduling state index " +
                            std::to_string(schedule.state) + " is not one of the " +
                            plural(n, "state"));
    }
    if (schedule.on == ScheduleOn::kReference && p == 0) {
      throw InvalidArgument("controller: a schedule on the reference needs a command");
    }
  }
  if (law->size() != m) {
    throw InvalidArgument("controller: the reaching law has " + std::to_string(law->size()) +
                          " channels for " + std::to_string(m) + " sliding variables");
  }
  return std::make_unique<SlidingModeController>(std::move(schedule), std::move(law),
                                                 std::move(smoothing), on);
}

std::unique_ptr<Controller> make_sliding_mode_controller(SlidingModeGains gains,
                                                         std::unique_ptr<ReachingLaw> law,
                                                         std::unique_ptr<Smoothing> smoothing,
                                                         NonlinearOn on) {
  GainSchedule one;
  one.sigma = {0.0};
  one.gains.push_back(std::move(gains));
  return make_scheduled_controller(std::move(one), std::move(law), std::move(smoothing), on);
}

}  // namespace smc
