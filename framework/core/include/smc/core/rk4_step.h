#pragma once
/// @file rk4_step.h
/// A plant's own RK4 step: the simulator's classic RK4 with the plant's do_derivatives called
/// directly, so that the compiler inlines it into the step. A simulation with the RK4
/// integrator then makes one call into the plugin per step instead of four, and keeps the
/// stages in registers. Opt in with one line in the plant class (n states, m inputs, both
/// fixed at compile time):
///
///     SMC_PLANT_RK4_STEP(MyPlant, 4, 1)
///
/// The step is the simulator's own RK4 over derivatives(), to rounding: inlined, Eigen may take
/// other vector paths through the same sums (it chooses them by the buffers' alignment), so an
/// entry can differ in its last bit. `smc plugins --check` and smc::testing::plant_is_consistent
/// verify the agreement.

#include <smc/core/plant.h>
#include <Eigen/Core>
#include <type_traits>

namespace smc {

/// One classic RK4 step of ẋ = f(t, x, u) from t0 to t1 with u (M entries) held, x (N
/// entries) advanced in place, where `f(t, x, u, dx)` evaluates the plant's derivatives with
/// the arguments of Plant::do_derivatives. The same operations per entry, in the same order,
/// as the simulator's RK4: x + (h/2) k1, x + (h/2) k2, x + h k3 and x + (h/6)(k1 + 2 k2 + 2 k3 +
/// k4). Allocates nothing. Returns true.
template <int N, int M, class F>
#if defined(__GNUC__)
// Inline f (which the compiler would otherwise call four times) and everything it calls.
[[gnu::flatten]]
#endif
inline bool
rk4_step(double t0, double t1, const double* u, double* x, const F& f) {
  static_assert(N > 0 && M > 0, "rk4_step: give the plant's state and input counts");
  using Vector = Eigen::Matrix<double, N, 1>;
  const double h = t1 - t0;
  const double hh = 0.5 * h;
  const Eigen::Map<const Eigen::Matrix<double, M, 1>> um(u);
  const Eigen::Ref<const Eigen::VectorXd> ur(um);
  Eigen::Map<Vector> xm(x);
  Vector k1, k2, k3, k4, tmp;
  f(t0, Eigen::Ref<const Eigen::VectorXd>(xm), ur, Eigen::Ref<Eigen::VectorXd>(k1));
  for (int i = 0; i < N; ++i) tmp[i] = x[i] + hh * k1[i];
  f(t0 + hh, Eigen::Ref<const Eigen::VectorXd>(tmp), ur, Eigen::Ref<Eigen::VectorXd>(k2));
  for (int i = 0; i < N; ++i) tmp[i] = x[i] + hh * k2[i];
  f(t0 + hh, Eigen::Ref<const Eigen::VectorXd>(tmp), ur, Eigen::Ref<Eigen::VectorXd>(k3));
  for (int i = 0; i < N; ++i) tmp[i] = x[i] + h * k3[i];
  f(t1, Eigen::Ref<const Eigen::VectorXd>(tmp), ur, Eigen::Ref<Eigen::VectorXd>(k4));
  const double h6 = h / 6.0;
  for (int i = 0; i < N; ++i) x[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return true;
}

}  // namespace smc

/// Inside a `final` plant class `Class` with `n` states and `m` inputs: its own RK4 step, with
/// its do_derivatives inlined (smc::rk4_step). A class that is not final does not compile (a
/// derived class's own do_derivatives would not be the one stepped). When the plant is
/// configured to other sizes, it declines (returns false) and the simulator steps through
/// derivatives().
#define SMC_PLANT_RK4_STEP(Class, n, m)                                                          \
  bool do_rk4_step(double t0, double t1, const double* u, double* x) const override {            \
    static_assert(std::is_final_v<Class>, "SMC_PLANT_RK4_STEP: declare " #Class " final");       \
    if (this->num_states() != (n) || this->num_inputs() != (m)) return false;                    \
    return ::smc::rk4_step<n, m>(                                                                \
        t0, t1, u, x,                                                                            \
        [this](double t, const Eigen::Ref<const Eigen::VectorXd>& xs,                            \
               const Eigen::Ref<const Eigen::VectorXd>& us,                                      \
               Eigen::Ref<Eigen::VectorXd> dx) { this->Class::do_derivatives(t, xs, us, dx); }); \
  }
