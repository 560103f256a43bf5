#pragma once
/// @file fixed_controller_config.h
/// [controller] kind = "fixed": a controller of given gains L, M, N, F and rho, with the
/// smoothing kind of [smoothing] at the width controller.delta.

#include <smc/core/controller.h>
#include <smc/core/operating_model.h>
#include <smc/core/plant.h>
#include <smc/core/reaching_law.h>
#include <smc/core/simulation.h>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <smc/compose/config.h>

namespace smc::compose {

/// A fixed-gain controller as configured.
struct FixedController {
  FixedGains gains;       ///< About the operating point (x_op, u_op, r_op), X_ss when used.
  std::string smoothing;  ///< The [smoothing] kind.
  double delta = 0.0;     ///< Its width: controller.delta (the kind's default without one).
  std::function<std::unique_ptr<Controller>()> make;  ///< A fresh controller per run.
};

/// Reads the gains of `controller` for a plant of `info`'s states and inputs tracking
/// `references` (L, N: m x n; M: k x n; F: m x p, absent without a reference; rho >= 0) and
/// the smoothing kind of `smoothing` with controller.delta as its width. The gains act on
/// deviations from `operating`'s point; with `on` = kError and a reference, X_ss is the
/// command generator's on `operating`'s model.
/// @throws ConfigError located at the offending key: a missing or mis-sized gain, a gain too
///         large, rho < 0, F without a [reference], smoothing.delta (the width is
///         controller.delta here), a delta the smoothing kind does not take or refuses.
FixedController read_fixed_controller(const Section& controller, const Section& smoothing,
                                      const PlantInfo& info, const OperatingModel& operating,
                                      const std::vector<TrackedReference>& references,
                                      NonlinearOn on);

}  // namespace smc::compose
