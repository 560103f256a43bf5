#pragma once
/// @file designers.h
/// Every surface designer as a component (component.h): built from its parameters for a
/// plant's linear model. A designer is one folder of designers/ whose source defines
/// `smc::designer::<folder>_component()`; the list is generated from the folders.

#include <smc/core/component.h>
#include <smc/core/linear_model.h>
#include <smc/core/surface_designer.h>
#include <memory>
#include <vector>

namespace smc {

/// A designer as a component: built from its parameters for the plant's nominal model.
using DesignerComponent = Component<std::unique_ptr<SurfaceDesigner>, const LinearModel&>;

/// Every surface designer, sorted by name ("eigenstructure", "lqr", "pole_placement").
const std::vector<DesignerComponent>& surface_designers();

/// The designer of a design that names none ([surface] designer, study::Problem, Python).
inline constexpr const char* kDefaultDesigner = "lqr";

}  // namespace smc
