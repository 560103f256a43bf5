#include <smc/core/integrator.h>
#include <utility>

namespace smc {

namespace {

// States up to this count get an RK4 of fixed size.
constexpr int kFixedRk4Up = 12;

// *p, loaded alone. A stage the plant has just written entry by entry, read back in 16-byte
// packets (as GCC vectorizes the stage loops), misses store forwarding: a stall of about 20
// cycles per pair of entries, several per stage. The empty asm keeps the load scalar.
inline double scalar(const double* p) {
  double v = *p;
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  asm("" : "+x"(v));
#endif
  return v;
}

using Pair = Eigen::Vector2d;
using PairIn = Eigen::Map<const Pair>;
using PairOut = Eigen::Map<Pair>;

// p[0], p[1] as one packet of two scalar loads.
inline Pair fresh_pair(const double* p) {
  return Pair(scalar(p), scalar(p + 1));
}

// t = x + c k, entry by entry, for n entries; k fresh from the plant. Pairs of x and t go in
// packets (t is the plant's next input, which it may read in packets).
inline void stage(const double* __restrict x, double c, const double* __restrict k,
                  double* __restrict t, Eigen::Index n) {
  Eigen::Index i = 0;
  for (; i + 2 <= n; i += 2) PairOut(t + i) = PairIn(x + i) + c * fresh_pair(k + i);
  if (i < n) t[i] = x[i] + c * scalar(k + i);
}

// One RK4 step per call. N > 0 fixes the state count at compile time: the four stage loops of a
// step unroll and the stage vectors live inside the object (a third fewer instructions than the
// loops over a run-time size, for the aircraft). N = Eigen::Dynamic serves every other size.
template <int N>
class Rk4 final : public Integrator {
  using Vector = Eigen::Matrix<double, N, 1>;

 public:
  explicit Rk4(Eigen::Index n) : n_(n), k1_(n), k2_(n), k3_(n), k4_(n), tmp_(n), rt_(tmp_) {}
  Rk4(const Rk4&) = delete;  // The views must not cross to another's buffers.
  Rk4& operator=(const Rk4&) = delete;

  void advance(const Plant& plant, double t0, double t1, const Eigen::VectorXd& u,
               Eigen::VectorXd& x) override {
    if (plant.rk4_step(t0, t1, u, x)) return;  // The plant's own (the same RK4, to rounding).
    const double h = t1 - t0;
    const double hh = 0.5 * h;
    const Eigen::Ref<const Eigen::VectorXd> xr(x), ur(u);
    const Eigen::Index n = N == Eigen::Dynamic ? n_ : N;
    double* __restrict xp = x.data();
    double* __restrict tp = tmp_.data();
    const double* __restrict k1 = k1_.data();
    const double* __restrict k2 = k2_.data();
    const double* __restrict k3 = k3_.data();
    const double* __restrict k4 = k4_.data();
    // The same operations per entry as x + (h/2) k1, ..., x + (h/6) (k1 + 2 k2 + 2 k3 + k4),
    // each stage read back by scalar loads (stage()). Outputs as fresh Maps: a stored Ref copied by
    // value goes through a 16-byte load of two 8-byte stores, which misses store forwarding.
    using Out = Eigen::Map<Eigen::VectorXd>;
    plant.derivatives(t0, xr, ur, Out(k1_.data(), n));
    stage(xp, hh, k1, tp, n);
    plant.derivatives(t0 + hh, rt_, ur, Out(k2_.data(), n));
    stage(xp, hh, k2, tp, n);
    plant.derivatives(t0 + hh, rt_, ur, Out(k3_.data(), n));
    stage(xp, h, k3, tp, n);
    plant.derivatives(t1, rt_, ur, Out(k4_.data(), n));
    const double h6 = h / 6.0;
    Eigen::Index i = 0;
    for (; i + 2 <= n; i += 2) {
      PairOut(xp + i) +=
          h6 * (PairIn(k1 + i) + 2.0 * PairIn(k2 + i) + 2.0 * PairIn(k3 + i) + fresh_pair(k4 + i));
    }
    if (i < n) xp[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + scalar(k4 + i));
  }

 private:
  Eigen::Index n_;
  Vector k1_, k2_, k3_, k4_, tmp_;
  // A view of tmp_ (which never moves) bound once: binding a Ref per call costs a construction.
  Eigen::Ref<const Eigen::VectorXd> rt_;
};

template <int... Sizes>
std::unique_ptr<Integrator> make_rk4_for(Eigen::Index n, std::integer_sequence<int, Sizes...>) {
  std::unique_ptr<Integrator> made;
  ((n == Sizes + 1 ? (made = std::make_unique<Rk4<Sizes + 1>>(n), 0) : 0), ...);
  return made ? std::move(made) : std::make_unique<Rk4<Eigen::Dynamic>>(n);
}

}  // namespace

namespace integrator {

const IntegratorComponent& rk4_component() {
  static const IntegratorComponent c{
      {"rk4", "classic fixed-step Runge-Kutta 4, one step per dt", {}, ParameterSet{}},
      [](const ParameterSet&, Eigen::Index n, double /*dt*/) {
        return make_rk4_for(n, std::make_integer_sequence<int, kFixedRk4Up>());
      }};
  return c;
}

}  // namespace integrator

}  // namespace smc
