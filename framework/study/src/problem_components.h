#pragma once
// The components of a Problem, built by name: the law and the smoothing the design and the
// controller both need. Internal to the study library.

#include <smc/core/component.h>
#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <smc/study/problem.h>
#include <memory>

namespace smc::study::detail {

inline std::unique_ptr<ReachingLaw> build_law(const Problem& p, Eigen::Index m) {
  return find_component(reaching_laws(), p.law.name, "reaching law").build(p.law.parameters, m);
}

inline std::unique_ptr<Smoothing> build_smoothing(const Problem& p) {
  return find_component(smoothings(), p.smoothing.name, "smoothing").build(p.smoothing.parameters);
}

}  // namespace smc::study::detail
