#pragma once
/// @file law_design.h
/// What a reaching law computes at design time. The design chain knows only the generic part
/// of every law (Φ and u = L x + (G B)⁻¹ ψ(s)); a law adds its own terms through
/// ReachingLaw::design() (for the unit-vector law: P1, M, N and the bound on ρ).

#include <smc/core/linear_model.h>
#include <smc/core/surface_designer.h>
#include <smc/core/uncertainty.h>
#include <smc/linalg/regular_form.h>
#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace smc {

/// What the rows or columns of a law's matrix stand for, for labelled reports.
enum class TermAxis { kSliding, kInputs, kStates };

/// One named matrix a law computed.
struct LawMatrix {
  std::string name;   ///< Key in design.json, e.g. "P1".
  std::string title;  ///< Heading in the text report, e.g. "M = P1 G".
  Eigen::MatrixXd value;
  TermAxis rows = TermAxis::kSliding;
  TermAxis cols = TermAxis::kStates;
  bool in_report = true;  ///< False for terms the report shows otherwise (Φ's eigenvalues).
};

/// The input of ReachingLaw::design(): the plant and the surface already designed.
struct LawDesignContext {
  const LinearModel& model;
  const linalg::RegularForm& regular_form;
  const Surface& surface;
  const std::optional<UncertaintyBounds>& uncertainty;  ///< For a bound on the law's gain.
};

/// The output of ReachingLaw::design().
struct LawDesign {
  std::string formula;  ///< The control it enforces, for reports.
  std::vector<LawMatrix> matrices;
  std::vector<std::pair<std::string, double>> scalars;  ///< E.g. {"rho", 10}.
  /// The law's own synthesis of the linear part, if it has one (the paper's L = −Θ T2 T);
  /// otherwise the chain uses L = (G B)⁻¹ (Φ G − G A).
  std::optional<Eigen::MatrixXd> L;
  std::optional<RhoBound> rho_bound;  ///< ρ from the uncertainty bounds, if the law has a ρ.
  /// Per input (m), the largest |u_i| the switching term (G B)⁻¹ ψ can give, in the input's
  /// units, with the hard sign (no smoothing): what the law's gain is worth at the actuator.
  /// ρ ‖row_i (G B)⁻¹‖₂ for the unit-vector law, Σ_j |(G B)⁻¹_ij| k_j for the relay laws; none
  /// for a law whose switching term grows with |s| (power rate, super-twisting).
  std::optional<Eigen::VectorXd> switching_peak;

  /// The matrix called `name`. @throws InvalidArgument if the law computed none.
  const Eigen::MatrixXd& matrix(const std::string& name) const;
  /// The scalar called `name`. @throws InvalidArgument if the law computed none.
  double scalar(const std::string& name) const;
};

}  // namespace smc
