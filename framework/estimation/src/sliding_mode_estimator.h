#pragma once
// The sampled sliding-mode observers (Walcott-Zak and Edwards-Spurgeon) flown inside
// Estimator::sample, shared by src/estimators/walcott_zak.cc and sliding_mode.cc.
//
// Both observers, in deviations and with G = A S − S A22s (sliding_mode_observer.h), read
//   x̂' = A (x̂ − S e) + B u + S A22s e + J ν,   e = C x̂ − y,   ν ∈ −ρ ∂‖F e‖,
// (Walcott-Zak: J = B, F = (C B)ᵀ P2; Edwards-Spurgeon: J = Gn = ‖C B‖ S, F = P2): the model
// runs on x̌ = x̂ − S e, the estimate with its output replaced by the measured one. At t_k:
//   x̄ = Φ x̌_{k−1} + Γ ũ_{k−1}                     (the exact ZOH of the model),
//   x̂_k = x̄ + T S A22s e_k + T J ν_k,  ν_k ∈ −ρ ∂‖F e_k‖   (backward Euler on the injection),
// so that e_k = C x̂_k − y_k solves (I − T A22s) e + T ρ C J ω = ē, ω ∈ ∂‖F e‖, ē = C x̄ − y_k.
// Because C J = s P2⁻¹ Fᵀ (s = 1, resp. ‖C B‖) and P2, A22s are diagonal, this is the
// optimality condition of min ½ eᵀ M e − bᵀ e + c ‖F e‖ with M = P2 (I − T A22s) diagonal,
// b = P2 ē, c = T ρ s: a unique solution, e = 0 on F e = 0 while ‖W⁻¹ F M⁻¹ b‖ ≤ c
// (W = F M⁻¹ Fᵀ), else one root of a secular equation (Newton's steps in a bracket).
// Then x̌_k = x̂_k − S e_k. The multiplier ν_k is the equivalent output injection; for the
// Edwards-Spurgeon observer the fault estimate is f̂ = T (C Γ)⁺ C J ν_k, exact for a fault
// held over the period once the reduced-order error N x̂ − N x has decayed.

#include <smc/core/component.h>
#include <smc/core/estimator.h>
#include <smc/estimation/sliding_mode_observer.h>
#include <Eigen/Core>
#include <string>
#include <vector>

namespace smc::detail {

/// What the sampled observer is built from.
struct SlidingModeEstimatorSpec {
  std::string name;              ///< Component name, for describe() and messages.
  std::string summary;           ///< describe()'s words.
  Eigen::MatrixXd S;             ///< n×p, C S = I, N S = 0.
  Eigen::MatrixXd N;             ///< (n−p)×n, the first rows of the canonical form's T.
  Eigen::MatrixXd R;             ///< n×(n−p).
  Eigen::VectorXd output_poles;  ///< p, A22s = diag.
  Eigen::VectorXd P2;            ///< p, the diagonal of P2.
  Eigen::MatrixXd J;             ///< n×k, the injection's direction.
  Eigen::MatrixXd F;             ///< k×p, ν ∈ −ρ ∂‖F e‖.
  double scale = 1.0;            ///< s with C J = s P2⁻¹ Fᵀ.
  double rho = 0.0;
  bool fault_signals = false;  ///< Write f̂ (m signals, "fault_<input>").
};

/// The design inputs of both members, read and checked against the context.
struct SlidingModeInputs {
  Eigen::VectorXcd sliding_poles;  ///< n − p − r of them.
  Eigen::VectorXd output_poles;    ///< p.
  double rho = 0.0;
};

/// Reads `sliding_poles`, `output_poles` and `rho` of component `name`.
/// @throws InvalidArgument for a context without C or with a bad period; DesignError for the
///         triple (rank C B < m, unstable zeros, ...); ParameterError for a wrong number of
///         sliding poles (naming n − p − r and the zeros), unstable or complex output poles, or
///         rho < 0.
SlidingModeInputs read_sliding_mode_inputs(const ParameterSet& p, const EstimatorContext& context,
                                           const std::string& name);

/// The parameters both members declare.
std::vector<ParameterSpec> sliding_mode_parameters();

class SlidingModeEstimator final : public Estimator {
 public:
  /// @throws DesignError (Stage::kEstimator) when the sampled reduced-order error N Φ R is not
  ///         stable at the period (spectral radius ≥ 1), or C Γ has rank < m (fault map).
  SlidingModeEstimator(SlidingModeEstimatorSpec spec, const EstimatorContext& context);

  Eigen::Index num_states() const override { return n_; }
  Eigen::Index num_inputs() const override { return m_; }
  Eigen::Index num_outputs() const override { return p_; }
  std::vector<std::string> signal_names() const override { return signal_names_; }
  std::string describe() const override;
  /// Refused: the implicit injection (a secular equation per sample) has no generator yet.
  CodeModel code_model() const override;
  void reset(const Eigen::Ref<const Eigen::VectorXd>& x0) override;
  void sample(const Eigen::Ref<const Eigen::VectorXd>& y, bool fresh,
              const Eigen::Ref<const Eigen::VectorXd>& u, double Ts,
              Eigen::Ref<Eigen::VectorXd> x_hat, Eigen::Ref<Eigen::VectorXd> signals) override;

  /// The last sample's multiplier ν (the equivalent output injection), size k.
  const Eigen::VectorXd& injection() const { return nu_; }
  /// The last sample's output error e_k = C x̂_k − y_k (deviations).
  const Eigen::VectorXd& output_error() const { return e_; }
  /// The last sample's secular-equation iterations (0: on the surface or no injection).
  int iterations() const { return iterations_; }
  /// The spectral radius of N Φ R, the sampled reduced-order error's map.
  double reduced_spectral_radius() const { return reduced_radius_; }

 private:
  void prepare(double T);  // The period's matrices (allocates; from the constructor).

  SlidingModeEstimatorSpec spec_;
  Eigen::Index n_, m_, p_, k_;
  Eigen::MatrixXd A_, B_, C_;
  Eigen::VectorXd x_op_, u_op_, y_op_;
  std::vector<std::string> signal_names_;
  double T_ = 0.0, c_ = 0.0, reduced_radius_ = 0.0;
  // The period's matrices.
  Eigen::MatrixXd Phi_, Gamma_, FMinv_, U_, TSA_, TJ_, fault_map_, Ft_;
  Eigen::VectorXd Minv_, w_;
  // State and work space (no allocation per sample).
  Eigen::VectorXd x_check_, x_bar_, x_hat_, du_, dy_, e_bar_, b_, g_, gh_, omega_, nu_, e_, fault_,
      tmp_p_;
  int iterations_ = 0;
  int bound_ = 0;
};

}  // namespace smc::detail
