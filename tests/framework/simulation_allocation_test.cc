// Simulation::step() must not allocate (simulation.h): every buffer is sized by the
// constructor. This executable replaces the global operator new/delete (every overload) and, on
// glibc, interposes malloc and friends too, since Eigen's dynamic matrices (and so any Eigen
// temporary) allocate through std::malloc, not operator new. It then counts the allocations of
// this thread across 2000 steps of every reaching law, smoothing and integrator of the
// registries (each built from its declared example) and of several control periods.

#include <gtest/gtest.h>

#include <chrono>

#include <smc/base/error.h>
#include <smc/core/controller.h>
#include <smc/core/integral_action.h>
#include <smc/core/integral_sliding.h>
#include <smc/core/plant.h>
#include <smc/core/reaching_law.h>
#include <smc/core/reference.h>
#include <smc/core/rk4_step.h>
#include <smc/core/sampled_controller.h>
#include <smc/core/simulation.h>
#include <smc/core/smoothing.h>
#include <smc/core/terminal_controller.h>
#include <smc/estimation/estimators.h>
#include <smc/linalg/c2d.h>
#include <Eigen/Core>
#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <memory>
#include <new>
#include <string>
#include <vector>
#include "support/component_examples.h"
#include "support/reference.h"
#include "support/sanitized.h"

// GCC says __SANITIZE_ADDRESS__; clang 14 says it only through __has_feature.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SMC_SANITIZED_ALLOCATOR 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SMC_SANITIZED_ALLOCATOR 1
#endif

namespace {

// Per thread, so that nothing else running in the process can make a test fail.
thread_local std::size_t t_allocations = 0;    // operator new, malloc, calloc, realloc, ...
thread_local std::size_t t_deallocations = 0;  // operator delete and free of a non-null pointer.
thread_local std::size_t t_largest = 0;        // The largest single request.

std::size_t noted(std::size_t size) {
  ++t_allocations;
  if (size > t_largest) t_largest = size;
  return size;
}

}  // namespace

// --- malloc and friends (glibc): count, then forward to glibc's own implementation. -----------
#if defined(__GLIBC__) && !defined(SMC_SANITIZED_ALLOCATOR)
#define SMC_COUNTS_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t size) noexcept;
void* __libc_calloc(std::size_t count, std::size_t size) noexcept;
void* __libc_realloc(void* p, std::size_t size) noexcept;
void* __libc_memalign(std::size_t alignment, std::size_t size) noexcept;
void* __libc_valloc(std::size_t size) noexcept;
void* __libc_pvalloc(std::size_t size) noexcept;
void __libc_free(void* p) noexcept;

void* malloc(std::size_t size) noexcept {
  return __libc_malloc(noted(size));
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  noted(count * size);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  return __libc_realloc(p, noted(size));
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  ++t_allocations;
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  ++t_allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  ++t_allocations;
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(std::size_t size) noexcept {
  ++t_allocations;
  return __libc_valloc(size);
}
void* pvalloc(std::size_t size) noexcept {
  ++t_allocations;
  return __libc_pvalloc(size);
}
void free(void* p) noexcept {
  if (p != nullptr) ++t_deallocations;
  __libc_free(p);
}
}  // extern "C"
#else
#define SMC_COUNTS_MALLOC 0
#endif

namespace {

void counted_free(void* p) noexcept {
#if !SMC_COUNTS_MALLOC
  if (p != nullptr) ++t_deallocations;
#endif
  std::free(p);  // Counted by free() itself when malloc is interposed.
}

void* counted_new(std::size_t size) {
#if !SMC_COUNTS_MALLOC
  noted(size);
#endif
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* counted_new(std::size_t size, std::align_val_t alignment) {
#if !SMC_COUNTS_MALLOC
  noted(size);
#endif
  const auto a = static_cast<std::size_t>(alignment);
  const std::size_t rounded = (std::max<std::size_t>(size, 1) + a - 1) / a * a;
  if (void* p = std::aligned_alloc(a, rounded)) return p;
  throw std::bad_alloc();
}

}  // namespace

// --- Every replaceable global allocation and deallocation function. ------------------------
void* operator new(std::size_t size) {
  return counted_new(size);
}
void* operator new[](std::size_t size) {
  return counted_new(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return counted_new(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return counted_new(size, alignment);
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  try {
    return counted_new(size, alignment);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  try {
    return counted_new(size, alignment);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept {
  counted_free(p);
}
void operator delete[](void* p) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  counted_free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  counted_free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  counted_free(p);
}

namespace {

struct Counts {
  std::size_t allocations;
  std::size_t deallocations;
};

Counts counts() {
  return {t_allocations, t_deallocations};
}

// Keeps the allocations of the counter checks from being optimized away.
void* volatile g_sink = nullptr;

struct alignas(64) OverAligned {
  double v[8];
};

// --- The counter counts. ---------------------------------------------------------------------

TEST(AllocationCounter, CountsOperatorNewAndDelete) {
  Counts before = counts();
  int* p = new int(7);
  g_sink = p;
  delete p;
  EXPECT_GE(counts().allocations - before.allocations, 1u);
  EXPECT_GE(counts().deallocations - before.deallocations, 1u);

  before = counts();
  double* a = new double[16];
  g_sink = a;
  delete[] a;
  EXPECT_GE(counts().allocations - before.allocations, 1u);
  EXPECT_GE(counts().deallocations - before.deallocations, 1u);

  before = counts();
  auto* o = new OverAligned;  // The aligned overloads.
  g_sink = o;
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(o) % alignof(OverAligned), 0u);
  delete o;
  EXPECT_GE(counts().allocations - before.allocations, 1u);
  EXPECT_GE(counts().deallocations - before.deallocations, 1u);

  before = counts();
  int* q = new (std::nothrow) int(3);
  g_sink = q;
  delete q;
  EXPECT_GE(counts().allocations - before.allocations, 1u);

  before = counts();
  std::vector<double> v(32, 1.0);
  g_sink = v.data();
  EXPECT_GE(counts().allocations - before.allocations, 1u);
}

TEST(AllocationCounter, CountsEigenHeapStorage) {
#if SMC_COUNTS_MALLOC
  const Counts before = counts();
  {
    Eigen::VectorXd v = Eigen::VectorXd::Ones(100);  // Through Eigen's aligned_malloc.
    g_sink = v.data();
    Eigen::MatrixXd m = v * v.transpose();
    g_sink = m.data();
  }
  EXPECT_GE(counts().allocations - before.allocations, 2u);
  EXPECT_GE(counts().deallocations - before.deallocations, 2u);
#else
  GTEST_SKIP() << "malloc is not interposed on this platform; only operator new is counted";
#endif
}

TEST(AllocationCounter, NothingCountedWithoutAllocation) {
  Eigen::VectorXd a = Eigen::VectorXd::Ones(8);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(8);
  const Counts before = counts();
  for (int i = 0; i < 100; ++i) b = a + 0.5 * b;  // Fused, no temporary.
  g_sink = b.data();
  EXPECT_EQ(counts().allocations - before.allocations, 0u);
  EXPECT_EQ(counts().deallocations - before.deallocations, 0u);
}

// --- The plant and the controllers. ----------------------------------------------------------

// p'' = sat(f): a double integrator whose force is limited to ±2; with OwnStep, it steps itself
// (SMC_PLANT_RK4_STEP), the RK4 path of the shipped plants.
template <bool OwnStep>
class DoubleIntegrator final : public smc::Plant {
 protected:
  smc::PlantInfo do_info() const override {
    smc::PlantInfo info;
    info.name = "double_integrator";
    info.version = "1.0.0";
    info.description = "p'' = f, |f| <= 2";
    info.state_names = {"p", "v"};
    info.input_names = {"f"};
    info.input_min = {-kLimit};
    info.input_max = {kLimit};
    return info;
  }
  smc::LinearModel do_linear_model() const override {
    smc::LinearModel model;
    model.A = (Eigen::MatrixXd(2, 2) << 0.0, 1.0, 0.0, 0.0).finished();
    model.B = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
    return model;
  }
  void do_derivatives(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) const override {
    dx(0) = x(1);
    dx(1) = std::clamp(u(0), -kLimit, kLimit);
  }
  bool do_rk4_step(double t0, double t1, const double* u, double* x) const override {
    if constexpr (OwnStep) {
      return smc::rk4_step<2, 1>(
          t0, t1, u, x,
          [this](double t, const Eigen::Ref<const Eigen::VectorXd>& xs,
                 const Eigen::Ref<const Eigen::VectorXd>& us,
                 Eigen::Ref<Eigen::VectorXd> dx) { do_derivatives(t, xs, us, dx); });
    } else {
      return false;
    }
  }

 private:
  static constexpr double kLimit = 2.0;
};

template <bool OwnStep = false>
const smc::Plant& plant() {
  static const auto p = [] {
    auto d = std::make_unique<DoubleIntegrator<OwnStep>>();
    d->configure({});
    return d;
  }();
  return *p;
}

using LawFactory = std::function<std::unique_ptr<smc::ReachingLaw>()>;
using SmoothingFactory = std::function<std::unique_ptr<smc::Smoothing>()>;

// Every reaching law of the registry, built from its example for the one sliding variable.
std::vector<std::pair<std::string, LawFactory>> laws() {
  std::vector<std::pair<std::string, LawFactory>> all;
  for (const smc::ReachingLawComponent& law : smc::reaching_laws()) {
    all.emplace_back(law.info.name, [&law] { return law.build(smc::test::example_of(law), 1); });
  }
  return all;
}

// Every smoothing of the registry, built from its example.
std::vector<std::pair<std::string, SmoothingFactory>> smoothings() {
  std::vector<std::pair<std::string, SmoothingFactory>> all;
  for (const smc::SmoothingComponent& smoothing : smc::smoothings()) {
    all.emplace_back(smoothing.info.name,
                     [&smoothing] { return smoothing.build(smc::test::example_of(smoothing)); });
  }
  return all;
}

// s = 2 p + v; u = W (Φ G − G A) x + F r + W ψ(s) with W = (G B)⁻¹ = 1, F = −L X_ss.
smc::SlidingModeGains gains_for(const smc::ReachingLaw& law) {
  const smc::LinearModel model = plant().linear_model();
  smc::SlidingModeGains g;
  g.G = (Eigen::MatrixXd(1, 2) << 2.0, 1.0).finished();
  g.W = smc::test::ref::inverse(Eigen::MatrixXd(g.G * model.B));
  g.L = g.W * (law.Phi() * g.G - g.G * model.A);
  g.X_ss = (Eigen::MatrixXd(2, 1) << 1.0, 0.0).finished();
  g.F = -g.L * g.X_ss;
  return g;
}

std::unique_ptr<smc::Controller> sliding_mode(const LawFactory& make_law,
                                              const SmoothingFactory& make_smoothing,
                                              smc::NonlinearOn on) {
  std::unique_ptr<smc::ReachingLaw> law = make_law();
  const smc::SlidingModeGains g = gains_for(*law);
  return smc::make_sliding_mode_controller(g, std::move(law), make_smoothing(), on);
}

// The paper's form with the gains as given: u = L x + F r + ρ g(|M e|) N e, about the origin
// or (`offsets`) about a nonzero operating point.
std::unique_ptr<smc::Controller> fixed_gain(const SmoothingFactory& make_smoothing,
                                            smc::NonlinearOn on, bool offsets = false) {
  smc::FixedGains g;
  g.L = (Eigen::MatrixXd(1, 2) << -6.0, -5.0).finished();
  g.M = (Eigen::MatrixXd(1, 2) << 2.0, 1.0).finished();
  g.N = -g.M;
  g.rho = 1.5;
  g.X_ss = (Eigen::MatrixXd(2, 1) << 1.0, 0.0).finished();
  g.F = -g.L * g.X_ss;
  if (offsets) {
    g.x_op = (Eigen::VectorXd(2) << 0.3, 0.0).finished();
    g.u_op = Eigen::VectorXd::Constant(1, -0.4);
    g.r_op = Eigen::VectorXd::Constant(1, 0.3);
  }
  return smc::make_fixed_gain_controller(g, make_smoothing(), on);
}

// The same gains scheduled over three points on the first state (scaled per point), with
// nonzero operating points, so that samples interpolate gains and offsets.
std::unique_ptr<smc::Controller> scheduled(const LawFactory& make_law,
                                           const SmoothingFactory& make_smoothing,
                                           smc::NonlinearOn on) {
  std::unique_ptr<smc::ReachingLaw> law = make_law();
  const smc::LinearModel model = plant().linear_model();
  smc::GainSchedule schedule;
  schedule.on = smc::ScheduleOn::kState;
  schedule.state = 0;
  for (const double sigma : {-0.5, 0.0, 0.5}) {
    smc::SlidingModeGains g;
    g.G = (Eigen::MatrixXd(1, 2) << 2.0 + sigma, 1.0).finished();
    g.W = smc::test::ref::inverse(Eigen::MatrixXd(g.G * model.B));
    g.L = g.W * (law->Phi() * g.G - g.G * model.A);
    g.X_ss = (Eigen::MatrixXd(2, 1) << 1.0, 0.0).finished();
    g.F = -g.L * g.X_ss;
    g.x_op = (Eigen::VectorXd(2) << 0.1 * sigma, 0.0).finished();
    g.u_op = Eigen::VectorXd::Constant(1, 0.2 * sigma);
    g.r_op = Eigen::VectorXd::Constant(1, 0.1 * sigma);
    schedule.sigma.push_back(sigma);
    schedule.gains.push_back(g);
  }
  return smc::make_scheduled_controller(schedule, std::move(law), make_smoothing(), on);
}

// Integral action on the first state around sliding-mode gains of [x_r; x], with limits that
// the integral respects.
std::unique_ptr<smc::Controller> integral(const LawFactory& make_law,
                                          const SmoothingFactory& make_smoothing,
                                          smc::NonlinearOn on) {
  std::unique_ptr<smc::ReachingLaw> law = make_law();
  const smc::LinearModel model = plant().linear_model();
  const Eigen::MatrixXd H = (Eigen::MatrixXd(1, 2) << 1.0, 0.0).finished();
  const smc::LinearModel a = smc::integral_augmented(model, H, {"x1"});
  smc::SlidingModeGains g;
  g.G = (Eigen::MatrixXd(1, 3) << 0.5, 2.0, 1.0).finished();
  g.W = smc::test::ref::inverse(Eigen::MatrixXd(g.G * a.B));
  g.L = g.W * (law->Phi() * g.G - g.G * a.A);
  g.X_ss = (Eigen::MatrixXd(3, 1) << 0.0, 1.0, 0.0).finished();
  g.F = -g.L * g.X_ss;
  return smc::make_integral_action_controller(
      H, smc::make_sliding_mode_controller(g, std::move(law), make_smoothing(), on),
      smc::InputLimits{{-100.0}, {100.0}});
}

// The same gains on an integral sliding surface.
std::unique_ptr<smc::Controller> integral_sliding(const LawFactory& make_law,
                                                  const SmoothingFactory& make_smoothing) {
  std::unique_ptr<smc::ReachingLaw> law = make_law();
  const smc::SlidingModeGains g = gains_for(*law);
  return smc::make_integral_sliding_controller(g, plant().linear_model(), std::move(law),
                                               make_smoothing());
}

// The same gains on a terminal surface of the position p (G = H A + 2 H is the
// linear-equivalent surface).
std::unique_ptr<smc::Controller> terminal(const LawFactory& make_law,
                                          const SmoothingFactory& make_smoothing,
                                          smc::TerminalKind kind) {
  std::unique_ptr<smc::ReachingLaw> law = make_law();
  const smc::SlidingModeGains g = gains_for(*law);
  smc::TerminalSurface t;
  t.kind = kind;
  t.positions = {plant().info().state_names.front()};
  t.H = (Eigen::MatrixXd(1, 2) << 1.0, 0.0).finished();
  t.beta = Eigen::VectorXd::Constant(1, 2.0);
  const Eigen::MatrixXd Phi = law->Phi();
  return smc::make_terminal_controller(g, plant().linear_model(), t, Phi, std::move(law),
                                       make_smoothing());
}

struct Case {
  std::string name;
  std::function<std::unique_ptr<smc::Controller>()> make;
};

// The same gains flown on the sampled model at the control period T, with the input limits of
// the plant and `delay` samples of computation delay predicted.
std::unique_ptr<smc::Controller> sampled(const LawFactory& make_law,
                                         const SmoothingFactory& make_smoothing,
                                         smc::Discretization d, int delay, double T) {
  std::unique_ptr<smc::ReachingLaw> law = make_law();
  const smc::LinearModel model = plant().linear_model();
  smc::SampledLawOptions o;
  o.delay = delay;
  o.u_min = Eigen::VectorXd::Constant(1, -2.0);
  o.u_max = Eigen::VectorXd::Constant(1, 2.0);
  const smc::SlidingModeGains g = gains_for(*law);
  return smc::make_sampled_controller(g, smc::linalg::c2d(model.A, model.B, T), std::move(law),
                                      make_smoothing(), d, o);
}

// Each law explicitly with each smoothing, and each law with an implicit step with none, both
// with and without a delay.
std::vector<Case> sampled_cases(double T) {
  std::vector<Case> all;
  for (const auto& [law_name, make_law] : laws()) {
    for (const int delay : {0, 1}) {
      const std::string late = delay > 0 ? ", one sample late" : "";
      for (const auto& [smoothing_name, make_smoothing] : smoothings()) {
        all.push_back({"explicit " + law_name + " + " + smoothing_name + late,
                       [make_law = make_law, make_smoothing = make_smoothing, delay, T] {
                         return sampled(make_law, make_smoothing, smc::Discretization::kExplicit,
                                        delay, T);
                       }});
      }
      if (!make_law()->has_implicit_step()) continue;
      all.push_back({"implicit " + law_name + late, [make_law = make_law, delay, T] {
                       return sampled(make_law, smc::make_no_smoothing,
                                      smc::Discretization::kImplicit, delay, T);
                     }});
    }
  }
  return all;
}

std::vector<Case> cases() {
  std::vector<Case> all;
  const std::vector<std::pair<std::string, LawFactory>> every_law = laws();
  for (const smc::NonlinearOn on : {smc::NonlinearOn::kState, smc::NonlinearOn::kError}) {
    const std::string where = on == smc::NonlinearOn::kState ? "state" : "error";
    for (const auto& [smoothing_name, make_smoothing] : smoothings()) {
      for (const auto& [law_name, make_law] : every_law) {
        all.push_back({law_name + " + " + smoothing_name + " on the " + where,
                       [make_law = make_law, make_smoothing = make_smoothing, on] {
                         return sliding_mode(make_law, make_smoothing, on);
                       }});
      }
      all.push_back(
          {"fixed gains + " + smoothing_name + " on the " + where,
           [make_smoothing = make_smoothing, on] { return fixed_gain(make_smoothing, on); }});
      all.push_back(
          {"fixed gains about an operating point + " + smoothing_name + " on the " + where,
           [make_smoothing = make_smoothing, on] { return fixed_gain(make_smoothing, on, true); }});
      const auto& [law_name, make_law] = every_law.back();
      all.push_back({"scheduled " + law_name + " + " + smoothing_name + " on the " + where,
                     [make_law = make_law, make_smoothing = make_smoothing, on] {
                       return scheduled(make_law, make_smoothing, on);
                     }});
      all.push_back({"integral sliding, " + law_name + " + " + smoothing_name + " (" + where + ")",
                     [make_law = make_law, make_smoothing = make_smoothing] {
                       return integral_sliding(make_law, make_smoothing);
                     }});
      if (on == smc::NonlinearOn::kError) {
        for (const smc::TerminalKind kind :
             {smc::TerminalKind::kTerminal, smc::TerminalKind::kNonsingular}) {
          const std::string surface =
              kind == smc::TerminalKind::kTerminal ? "terminal" : "nonsingular terminal";
          for (const auto& [any_law, make_any] : every_law) {
            all.push_back({surface + " surface, " + any_law + " + " + smoothing_name,
                           [make_law = make_any, make_smoothing = make_smoothing, kind] {
                             return terminal(make_law, make_smoothing, kind);
                           }});
          }
        }
      }
      all.push_back({"integral action, " + law_name + " + " + smoothing_name + " on the " + where,
                     [make_law = make_law, make_smoothing = make_smoothing, on] {
                       return integral(make_law, make_smoothing, on);
                     }});
    }
  }
  return all;
}

// Under the sanitizers (a step costs ten to twenty times more) the same cases on shorter runs.
constexpr int kCountedSteps = smc::test::kSanitized ? 500 : 2000;
constexpr double kRunSeconds = smc::test::kSanitized ? 0.6 : 2.5;  // At dt = 1 ms.

// Builds each case's Simulation (kRunSeconds), then counts over kCountedSteps step() calls.
enum class Perturbed { kNo, kNoiseAndInputDisturbance, kNoiseAndDisturbanceThroughC };

// `integrator` (a member of smc::integrators()) with its example parameters.
void expect_steps_do_not_allocate(const std::string& integrator, int control_every,
                                  Perturbed perturbed = Perturbed::kNo, bool own_step = false) {
  smc::SimulationOptions options;
  if (perturbed != Perturbed::kNo) {
    options.noise.std = Eigen::Vector2d(0.01, 0.02);
    options.noise.bias = Eigen::Vector2d(0.001, 0.0);
    options.noise.bandwidth_hz = 5.0;
    options.disturbance.signal = smc::make_sine_reference(0.1, 2.0);
    if (perturbed == Perturbed::kNoiseAndInputDisturbance) {
      options.disturbance.input = 0;
    } else {
      options.disturbance.C = Eigen::Vector2d(0.0, 1.0);
    }
  }
  options.integrator = integrator;
  options.integrator_parameters =
      smc::test::example_of(smc::find_component(smc::integrators(), integrator, "integrator"));
  options.dt = 1e-3;
  options.t_final = kRunSeconds;
  options.control_period = control_every * options.dt;
  options.x0 = Eigen::Vector2d(1.0, 0.0);
  const std::vector<smc::TrackedReference> references = {
      {0, std::shared_ptr<const smc::Reference>(smc::make_sine_reference(0.5, 0.5))}};
  std::vector<Case> all = cases();
  // Per placement and smoothing: each law, fixed gains with and without offsets, a schedule,
  // integral sliding, integral action; and on the error, each law on both terminal surfaces.
  ASSERT_EQ(all.size(), 2u * smc::smoothings().size() * (smc::reaching_laws().size() + 5u) +
                            2u * smc::smoothings().size() * smc::reaching_laws().size());
  std::size_t implicit = 0;
  for (const auto& [name, make_law] : laws()) implicit += make_law()->has_implicit_step();
  ASSERT_GE(implicit, 4u);  // constant_rate, exponential, unit_vector, super_twisting.
  const std::vector<Case> on_the_sampled_model = sampled_cases(options.control_period);
  ASSERT_EQ(on_the_sampled_model.size(),
            2u * (smc::reaching_laws().size() * smc::smoothings().size() + implicit));
  all.insert(all.end(), on_the_sampled_model.begin(), on_the_sampled_model.end());
  for (const Case& c : all) {
    SCOPED_TRACE(c.name);
    const std::unique_ptr<smc::Controller> controller = c.make();
    const smc::Plant& flown = own_step ? plant<true>() : plant<false>();
    if (own_step) {  // The counted steps must take the plant's own step.
      Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0);
      ASSERT_TRUE(flown.rk4_step(0.0, options.dt, Eigen::VectorXd::Zero(1), x));
    }
    smc::Simulation sim(flown, *controller, references, options);
    ASSERT_FALSE(sim.done());
    const Counts before = counts();
    for (int i = 0; i < kCountedSteps; ++i) sim.step();
    const Counts after = counts();
    // Every counted call was a real step: the run neither ended nor stopped.
    ASSERT_FALSE(sim.done()) << "the run ended within the counted steps";
    EXPECT_EQ(after.allocations - before.allocations, 0u)
        << "allocations in " << kCountedSteps << " steps";
    EXPECT_EQ(after.deallocations - before.deallocations, 0u)
        << "deallocations in " << kCountedSteps << " steps";
    const smc::SimulationResult result = [&] {
      while (!sim.done()) sim.step();
      return sim.finish();
    }();
    EXPECT_TRUE(result.completed()) << result.message;
  }
}

TEST(SimulationStepAllocation, EveryIntegratorEveryStep) {
  for (const smc::IntegratorComponent& integrator : smc::integrators()) {
    SCOPED_TRACE(integrator.info.name);
    expect_steps_do_not_allocate(integrator.info.name, 1);
  }
}

TEST(SimulationStepAllocation, EveryIntegratorControlEveryFifthStep) {
  for (const smc::IntegratorComponent& integrator : smc::integrators()) {
    SCOPED_TRACE(integrator.info.name);
    expect_steps_do_not_allocate(integrator.info.name, 5);
  }
}

TEST(SimulationStepAllocation, Rk4ThroughThePlantsOwnStep) {
  expect_steps_do_not_allocate("rk4", 1, Perturbed::kNo, true);
}

TEST(SimulationStepAllocation, Rk4WithNoiseAndAnInputDisturbance) {
  expect_steps_do_not_allocate("rk4", 1, Perturbed::kNoiseAndInputDisturbance);
}

TEST(SimulationStepAllocation, Dopri5WithNoiseAndADisturbanceThroughC) {
  expect_steps_do_not_allocate("dopri5", 5, Perturbed::kNoiseAndDisturbanceThroughC);
}

// Output feedback: every estimator of the registry (its example, on y = x with noise per output
// and a sensor read every second control instant, so that both the correcting and the
// predicting sample are counted) in the loop of a sliding-mode controller.
TEST(SimulationStepAllocation, EveryEstimatorInTheLoop) {
  for (const smc::EstimatorComponent& e : smc::estimators()) {
    SCOPED_TRACE(e.info.name);
    smc::SimulationOptions options;
    options.dt = 1e-3;
    options.t_final = kRunSeconds;
    options.control_period = 2e-3;
    options.x0 = Eigen::Vector2d(1.0, 0.0);
    options.measurement.C = Eigen::MatrixXd::Identity(2, 2);
    options.measurement.names = {"x1", "x2"};
    options.measurement.noise.std = Eigen::Vector2d(1e-3, 2e-3);
    options.measurement.noise.bandwidth_hz = 20.0;
    options.measurement.period = 4e-3;
    options.disturbance.signal = smc::make_sine_reference(0.1, 2.0);
    options.disturbance.input = 0;
    smc::EstimatorContext c = smc::test::example_estimator_context();
    c.period = options.control_period;
    c.sensor_period = options.measurement.period;
    const std::unique_ptr<smc::Estimator> estimator = e.build(smc::test::example_of(e), c);
    const std::vector<std::pair<std::string, LawFactory>> every_law = laws();
    // A sliding-mode controller, and integral action (which integrates the sensed output).
    for (const bool with_integral : {false, true}) {
      SCOPED_TRACE(with_integral ? "integral action" : "sliding mode");
      const std::unique_ptr<smc::Controller> controller =
          with_integral ? integral(every_law.front().second, smoothings().front().second,
                                   smc::NonlinearOn::kError)
                        : sliding_mode(every_law.front().second, smoothings().front().second,
                                       smc::NonlinearOn::kError);
      const std::vector<smc::TrackedReference> references = {
          {0, std::shared_ptr<const smc::Reference>(smc::make_sine_reference(0.5, 0.5))}};
      smc::Simulation sim(plant(), *controller, references, options, {}, estimator.get());
      const Counts before = counts();
      for (int i = 0; i < kCountedSteps; ++i) sim.step();
      const Counts after = counts();
      ASSERT_FALSE(sim.done());
      EXPECT_EQ(after.allocations - before.allocations, 0u)
          << "allocations in " << kCountedSteps << " steps";
      EXPECT_EQ(after.deallocations - before.deallocations, 0u);
      while (!sim.done()) sim.step();
      const smc::SimulationResult result = sim.finish();
      EXPECT_TRUE(result.completed()) << result.message;
    }
  }
}

// A run's control record (240 KB here) and the chatter FFT's buffers (128 KB) are kept by the
// thread: a second run of the same length allocates neither again.
TEST(SimulationRecordReuse, ASecondRunOnTheSameThreadAllocatesNoLargeBuffer) {
  smc::SimulationOptions options;
  options.dt = 1e-3;
  options.t_final = 10.0;
  options.log_trajectory = false;
  options.x0 = Eigen::Vector2d(1.0, 0.0);
  const std::vector<smc::TrackedReference> references = {
      {0, std::shared_ptr<const smc::Reference>(smc::make_sine_reference(0.5, 0.5))}};
  const std::vector<Case> all = cases();
  const auto unit_vector = std::find_if(all.begin(), all.end(), [](const Case& c) {
    return c.name == "unit_vector + none on the state";
  });
  ASSERT_NE(unit_vector, all.end());
  const auto run = [&] {
    const std::unique_ptr<smc::Controller> controller = unit_vector->make();
    return smc::simulate(plant(), *controller, references, options);
  };
  t_largest = 0;
  const smc::SimulationResult first = run();
  ASSERT_TRUE(first.completed()) << first.message;
  EXPECT_GE(t_largest, std::size_t{128} << 10) << "the first run should allocate its buffers";
  t_largest = 0;
  const smc::SimulationResult again = run();
  ASSERT_TRUE(again.completed()) << again.message;
  EXPECT_LT(t_largest, std::size_t{64} << 10) << "a request of " << t_largest << " bytes";
  // The reused (stale) buffers change nothing: the same metrics to the bit.
  const smc::InputMetrics &a = first.metrics.inputs.at(0), &b = again.metrics.inputs.at(0);
  EXPECT_EQ(a.high_frequency_fraction, b.high_frequency_fraction);
  EXPECT_GT(a.high_frequency_fraction, 0.0);
  EXPECT_EQ(a.total_variation_rate, b.total_variation_rate);
  EXPECT_EQ(first.metrics.reaching_time, again.metrics.reaching_time);
  EXPECT_EQ(first.metrics.sliding.at(0).max_abs, again.metrics.sliding.at(0).max_abs);
}

// A run beyond the step or memory limit is refused at once, before any large buffer exists.
TEST(SimulationResourceLimits, HugeRunsAreRefusedFastWithoutLargeAllocations) {
  struct Huge {
    double t_final, dt;
    int output_every;
    const char* expected;
  };
  for (const Huge& h : {Huge{1e9, 1e-9, 1, "max_steps"}, Huge{15.0, 1e-7, 1, "max_steps"},
                        Huge{1e4, 1e-3, 1, "max_memory_mb"}}) {
    SCOPED_TRACE(h.expected);
    smc::SimulationOptions options;
    options.t_final = h.t_final;
    options.dt = h.dt;
    options.output_every = h.output_every;
    options.max_memory_mb = 64.0;
    const std::unique_ptr<smc::Controller> controller = cases().front().make();
    t_largest = 0;
    const auto start = std::chrono::steady_clock::now();
    try {
      smc::Simulation sim(plant(), *controller, {}, options);
      ADD_FAILURE() << "not refused";
    } catch (const smc::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(h.expected), std::string::npos) << e.what();
    }
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));  // No hang.
    EXPECT_LT(t_largest, std::size_t{1} << 20) << "a request of " << t_largest << " bytes";
  }
  // The log's share follows output_every: logging every 1000th of 1e7 steps saves (almost) the
  // whole log of 1e7 rows of 6 columns (t, 2 states, 1 input, s, actual input).
  smc::SimulationOptions fits;
  fits.t_final = 1e4;
  fits.dt = 1e-3;
  fits.output_every = 1000;
  const double thinned = smc::simulation_memory_bytes(fits, 2, 1, 1, 0);
  fits.output_every = 1;
  const double full = smc::simulation_memory_bytes(fits, 2, 1, 1, 0);
  EXPECT_GE(full - thinned, 0.999 * 1e7 * 6 * 8);
  EXPECT_LE(full - thinned, 1e7 * 6 * 8);
}

}  // namespace
