#pragma once
/// @file reaching_law.h
/// Reaching laws ṡ = Φ s + ψ(s) for the sliding variable s = G x. With the plant's nominal
/// model the control that enforces them is u = (G B)⁻¹ ((Φ G − G A) x + ψ(s)): the linear part
/// comes from Φ, the nonlinear part ψ calls its Smoothing for every discontinuity.
///
/// Every law is a component (component.h): reaching_laws() lists them with their parameters,
/// and each is built from a ParameterSet for m sliding variables. A law is one file in
/// framework/src/laws/ that defines `smc::reaching_law::<name>_component()`.

#include <smc/core/code_model.h>
#include <smc/core/component.h>
#include <smc/core/smoothing.h>
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace smc {

struct LawDesign;
struct LawDesignContext;

/// One reaching law. Stateful laws (super-twisting) keep their state between samples; call
/// reset() before a new run.
class ReachingLaw {
 public:
  virtual ~ReachingLaw() = default;

  /// Registry name ("unit_vector", "constant_rate", ...).
  virtual std::string name() const = 0;

  /// Number of sliding variables m.
  virtual Eigen::Index size() const = 0;

  /// The linear part Φ (m×m) of ṡ = Φ s + ψ(s).
  virtual const Eigen::MatrixXd& Phi() const = 0;

  /// ψ(s) at a sample instant, written to `psi` (size m). Must not allocate.
  virtual void psi(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
                   Eigen::Ref<Eigen::VectorXd> psi) const = 0;

  /// Advances the law's own state over one control period `Ts` after psi() at `s`.
  virtual void advance(const Eigen::Ref<const Eigen::VectorXd>& /*s*/,
                       const Smoothing& /*smoothing*/, double /*Ts*/) {}

  /// Clears the law's own state.
  virtual void reset() {}

  /// The law on the sampled nominal model, explicitly (forward Euler, Gao, Wang & Homaifa
  /// 1995): s_next = s + T (Φ s + ψ(s)), the sliding variable the control places at the next
  /// sample; then advance(s, smoothing, T). For the exponential law this is Gao's discrete
  /// reaching law (1 − qT) s − kT sgn s. Must not allocate.
  virtual void explicit_step(const Eigen::Ref<const Eigen::VectorXd>& s, const Smoothing& smoothing,
                             double T, Eigen::Ref<Eigen::VectorXd> s_next);

  /// Whether the step from s (explicit_step(), or implicit_step() when `implicit`) reaches or
  /// crosses s = 0 in every channel, without advancing the law's state: the test of a sampled
  /// law's sliding regime. `work` has m entries. The default evaluates the explicit step and is
  /// false for an implicit one. Must not allocate.
  virtual bool step_reaches_zero(const Eigen::Ref<const Eigen::VectorXd>& s,
                                 const Smoothing& smoothing, double T, bool implicit,
                                 Eigen::Ref<Eigen::VectorXd> work) const;

  /// True for a law that has implicit_step().
  virtual bool has_implicit_step() const { return false; }

  /// Readies implicit_step() for the period T (factors that depend on T). Call once before
  /// the run, not per sample; may allocate.
  virtual void prepare_implicit(double /*T*/) {}

  /// The law on the sampled nominal model, implicitly (backward Euler, Acary & Brogliato 2010):
  /// s_next solves s_next ∈ s + T (Φ s_next + ψ(s_next)) with every sign and unit vector
  /// set-valued at zero (so s_next is exactly 0 once the step can reach it), and the law's own
  /// state advances with it. The unit-vector law steps its linear part first,
  /// ŝ = (I − T Φ)⁻¹ s, then solves s_next ∈ ŝ + T ψ(s_next) exactly. No smoothing. Only where
  /// has_implicit_step(), after prepare_implicit(T). Must not allocate, and any inner solve stops
  /// within implicit_iteration_bound() iterations.
  virtual void implicit_step(const Eigen::Ref<const Eigen::VectorXd>& s, double T,
                             Eigen::Ref<Eigen::VectorXd> s_next);

  /// The iterations of the last implicit_step()'s inner solve (0 for a closed form).
  virtual int implicit_iterations() const { return 0; }

  /// The most iterations implicit_step() can take (0 for a closed form).
  virtual int implicit_iteration_bound() const { return 0; }

  /// True for a law defined only on the sampled model (discrete_equivalent): it has no
  /// continuous-time form to emulate.
  virtual bool sampled_only() const { return false; }

  /// What the law computes at design time once the surface is known. The default reports Φ
  /// as "Phi" and leaves L to the chain; the unit-vector law adds P1, M, N, ρ and its bound.
  /// @throws InvalidArgument or DesignError when the law cannot serve this surface.
  virtual LawDesign design(const LawDesignContext& context) const;

  /// The law as `smc codegen` generates it (its constants and its state's initial value), or a
  /// refusal naming it and why. Default: refused. Does not throw.
  virtual CodeModel code_model() const;
};

/// A reaching law as a component: built from its parameters for m sliding variables.
using ReachingLawComponent = Component<std::unique_ptr<ReachingLaw>, Eigen::Index>;

/// Every reaching law, sorted by name.
const std::vector<ReachingLawComponent>& reaching_laws();

/// The law of a design that names none ([reaching] law, study::Problem, Python).
inline constexpr const char* kDefaultReachingLaw = "unit_vector";

/// Ryan-Corless unit vector (Eqs. 15-20): Φ = Λ3*, ψ = −ρ P1 s / (‖P1 s‖ + δ) with
/// P1 Λ3* + Λ3*ᵀ P1 + I = 0; the unit vector comes from the Smoothing.
/// @throws ParameterError for a non-square, non-finite or non-Hurwitz Λ3* ("lambda") or
///         ρ < 0 ("rho").
std::unique_ptr<ReachingLaw> make_unit_vector_reaching(const Eigen::MatrixXd& Lambda3_star,
                                                       double rho);

/// Constant rate: ṡ = −k sgn s (per component, k > 0).
/// @throws ParameterError unless every k is > 0 and finite.
std::unique_ptr<ReachingLaw> make_constant_rate_reaching(const Eigen::VectorXd& k);

/// Exponential: ṡ = −k sgn s − q s (k ≥ 0, q > 0 per component).
/// @throws ParameterError for sizes or values out of range.
std::unique_ptr<ReachingLaw> make_exponential_reaching(const Eigen::VectorXd& k,
                                                       const Eigen::VectorXd& q);

/// Power rate: ṡ = −k |s|^α sgn s (k > 0, 0 < α < 1).
/// @throws ParameterError for sizes or values out of range.
std::unique_ptr<ReachingLaw> make_power_rate_reaching(const Eigen::VectorXd& k, double alpha);

/// Super-twisting: ṡ = −k1 |s|^½ sgn s + w, ẇ = −k2 sgn s per component, w integrated by
/// forward Euler at the control sample times (k1, k2 > 0).
/// @throws ParameterError for sizes or values out of range.
std::unique_ptr<ReachingLaw> make_super_twisting_reaching(const Eigen::VectorXd& k1,
                                                          const Eigen::VectorXd& k2);

/// Utkin's discrete equivalent control (Utkin 1993; Utkin, Guldner & Shi, ch. 9): on the
/// sampled nominal model the control places s[k+1] = 0, scaled into the input limits when it is
/// beyond them. Only on the sampled model (sampled_only()); Φ = 0 and ψ = 0.
std::unique_ptr<ReachingLaw> make_discrete_equivalent_reaching(Eigen::Index m);

/// Double power: ṡ = −(k1 |s|^α1 + k2 |s|^α2) sgn s per component (k1, k2 > 0,
/// 0 < α1 < 1 < α2 ≤ 10): fixed-time reaching.
/// @throws ParameterError for sizes or values out of range.
std::unique_ptr<ReachingLaw> make_double_power_reaching(const Eigen::VectorXd& k1,
                                                        const Eigen::VectorXd& k2, double alpha1,
                                                        double alpha2);

}  // namespace smc
