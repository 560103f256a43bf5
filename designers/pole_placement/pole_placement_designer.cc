#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/designers/designers.h>
#include <smc/designers/pole_placement.h>
#include <smc/designers/sliding_poles.h>
#include <smc/linalg/pinv.h>
#include <smc/linalg/place.h>
#include <smc/linalg/svd.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace smc {

namespace {

using Complex = std::complex<double>;
using Eigen::Index;

constexpr const char* kName = "pole_placement";
constexpr double kSameTol = 1e-10;  // As in linalg::place: relative tolerance for equal poles.

std::string format(Complex z) {
  return format_complex(z);
}

double scale_of(Complex z) {
  return std::max(1.0, std::abs(z));
}

// Every complex pole needs its own conjugate partner (within kSameTol).
void check_conjugate_pairs(const Eigen::VectorXcd& poles) {
  const Index n = poles.size();
  std::vector<bool> used(static_cast<std::size_t>(n), false);
  const auto is_real = [](Complex z) { return std::abs(z.imag()) <= kSameTol * scale_of(z); };
  for (Index i = 0; i < n; ++i) {
    if (is_real(poles(i)) || used[static_cast<std::size_t>(i)]) continue;
    const Complex target = std::conj(poles(i));
    Index best = -1;
    for (Index j = 0; j < n; ++j) {
      if (j == i || used[static_cast<std::size_t>(j)] || is_real(poles(j))) continue;
      if (poles(j).imag() * poles(i).imag() >= 0.0) continue;
      if (best < 0 || std::abs(poles(j) - target) < std::abs(poles(best) - target)) best = j;
    }
    if (best < 0 || std::abs(poles(best) - target) > kSameTol * scale_of(target)) {
      throw ParameterError(kName, "poles",
                           "pole " + format(poles(i)) + " has no conjugate partner " +
                               format(target) +
                               "; complex sliding poles must come in conjugate pairs");
    }
    used[static_cast<std::size_t>(i)] = used[static_cast<std::size_t>(best)] = true;
  }
}

Index max_multiplicity(const Eigen::VectorXcd& poles, Complex* which) {
  Index most = 0;
  for (Index i = 0; i < poles.size(); ++i) {
    Index count = 0;
    for (Index j = 0; j < poles.size(); ++j) {
      if (std::abs(poles(j) - poles(i)) <= kSameTol * scale_of(poles(i))) ++count;
    }
    if (count > most) {
      most = count;
      *which = poles(i);
    }
  }
  return most;
}

}  // namespace

PolePlacementDesigner::PolePlacementDesigner(Eigen::VectorXcd poles) : poles_(std::move(poles)) {
  designer::check_finite_poles(poles_, kName);
  check_conjugate_pairs(poles_);
  for (const Complex& p : poles_) designer::check_stable_pole(p, kName);
}

Surface PolePlacementDesigner::design(const linalg::RegularForm& rf) const {
  return place_surface(rf, poles_);
}

Surface PolePlacementDesigner::design_discrete(const linalg::RegularForm& rf, double T) const {
  if (!(T > 0.0) || !std::isfinite(T)) {
    throw InvalidArgument("pole_placement: the sample period must be > 0 and finite");
  }
  const Eigen::VectorXcd z = (poles_ * T).array().exp().matrix();
  Surface surface = place_surface(rf, z);
  surface.notes.push_back("the sampled sliding poles are z = exp(s T) of the requested s, at T = " +
                          format_number(T));
  return surface;
}

Surface PolePlacementDesigner::place_surface(const linalg::RegularForm& rf,
                                             const Eigen::VectorXcd& poles) const {
  designer::check_regular_form(rf, kName);
  designer::check_pole_count(poles, rf, kName);
  const Index m = rf.m();
  const Index r = rf.n() - m;
  if (r == 0) {
    Surface surface = make_surface(name(), rf, Eigen::MatrixXd::Zero(m, 0));
    surface.diagnostics = {
        {"max_pole_error", 0.0}, {"eigenvector_condition", 1.0}, {"a12_rank", 0.0}};
    surface.notes.push_back("m = n: there are no sliding poles to place");
    return surface;
  }

  // Effective virtual input: the range of A12 (A12 = U_q Σ_q V_qᵀ, K = V_q K_q).
  const Index q = linalg::rank(rf.A12);
  Complex repeated(0.0, 0.0);
  const Index multiplicity = max_multiplicity(poles, &repeated);
  if (q > 0 && multiplicity > q) {  // q = 0: place() reports the uncontrollable modes.
    throw ParameterError(kName, "poles",
                         "pole " + format(repeated) + " is requested " +
                             std::to_string(multiplicity) +
                             " times but rank A12 = " + std::to_string(q) +
                             "; a sliding pole may repeat at most rank A12 times, so spread them");
  }
  Eigen::MatrixXd K;
  linalg::PlaceResult placed;
  if (q == m) {
    placed = linalg::place(rf.A11, rf.A12, poles);
    K = placed.K;
  } else {
    const linalg::Svd d = linalg::svd(rf.A12);
    const Eigen::MatrixXd A12q = d.U.leftCols(q) * d.S.head(q).asDiagonal();
    placed = linalg::place(rf.A11, A12q, poles);
    K = d.V.leftCols(q) * placed.K;
  }

  Surface surface = make_surface(name(), rf, K);
  surface.diagnostics.emplace_back("max_pole_error", placed.max_pole_error);
  surface.diagnostics.emplace_back("eigenvector_condition", placed.eigenvector_condition);
  surface.diagnostics.emplace_back("a12_rank", static_cast<double>(q));
  if (q < m) {
    surface.notes.push_back("A12 has rank " + std::to_string(q) + " < m = " + std::to_string(m) +
                            ": the sliding poles were placed with the " + std::to_string(q) +
                            "-dimensional range of A12 (K = V_r K_r)");
  }
  return surface;
}

namespace designer {

const DesignerComponent& pole_placement_component() {
  static const DesignerComponent c{
      {kName,
       "Places the n - m sliding poles (poles = [real, [re, im], ...])",
       {poles_parameter()},
       parameter_set({{"poles", Eigen::VectorXd(Eigen::VectorXd::Constant(1, -2.0))}})},
      [](const ParameterSet& p, const LinearModel& model) -> std::unique_ptr<SurfaceDesigner> {
        return std::make_unique<PolePlacementDesigner>(sliding_poles_of(
            p.complex_vector("poles"), model.num_states() - model.num_inputs(), kName));
      }};
  return c;
}

}  // namespace designer

}  // namespace smc
