#pragma once
// PREFIX_test_vectors.h: consecutive samples of the library controller. Internal.

#include <smc/codegen/generate.h>
#include <string>

#include "c_writer.h"

namespace smc::codegen::detail {

/// The tolerance the generated step meets against the library on these vectors: relative to
/// each input's largest |u| over the vectors (1e-13 in double, 1e-5 in float).
double vector_tolerance(Real real);

std::string test_vectors(const ControllerSpec& spec, const Target& target, const CWriter& w);

}  // namespace smc::codegen::detail
