#pragma once
/// @file operating_model.h
/// The point a design starts from: the plant's operating point, or a trim of it, and the
/// linear model about that point.

#include <smc/core/linear_model.h>
#include <smc/core/plant.h>
#include <smc/core/trim.h>
#include <optional>

namespace smc {

/// An operating point and the linear model of the deviations x̃ = x − x_op, ũ = u − u_op.
struct OperatingModel {
  OperatingPoint point;
  LinearModel model;
  std::optional<TrimResult> trim;  ///< How the point was found, when it was trimmed.
};

/// Without a trim: the plant's operating_point() and linear_model() (its own nominal model).
/// With one: trim(plant, *spec), and the truth model linearized numerically at that point.
/// @throws InvalidArgument or DesignError as Plant::linear_model() and trim() do.
OperatingModel operating_model(const Plant& plant, const std::optional<TrimSpec>& spec);

}  // namespace smc
