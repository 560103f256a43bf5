#pragma once
/// @file evaluate.h
/// Design and fly a Problem many times with a few values changed, without reloading the plant:
/// the study API under `smc tune`, `smc compare`, `smc montecarlo`, MPI and Python.

#include <smc/core/controller.h>
#include <smc/core/design.h>
#include <smc/core/simulation.h>
#include <smc/plugin_loader.h>
#include <smc/study/problem.h>
#include <memory>
#include <string>
#include <vector>

namespace smc::study {

/// A Problem bound to a loaded plant. Construction checks every component once; evaluations
/// then only build, design and fly. Immutable and safe to share between threads; each thread
/// flies its own plant instance (make_plant()).
class PreparedProblem {
 public:
  /// @throws ParameterError for a component parameter, InvalidArgument for unknown component
  ///         names, options that do not fit the plant or a tracked state it lacks.
  PreparedProblem(LoadedPlant plant, Problem problem);

  const Problem& problem() const { return problem_; }
  const LoadedPlant& plant() const { return plant_; }
  const LinearModel& model() const { return model_; }
  /// Index of the state the reference drives (when the problem has a reference).
  Eigen::Index reference_state() const { return reference_state_; }

  /// A fresh instance of the plant from the library already loaded, configured like the first.
  std::shared_ptr<Plant> make_plant() const { return plant_.make_instance(); }

 private:
  LoadedPlant plant_;
  Problem problem_;
  LinearModel model_;
  Eigen::Index reference_state_ = -1;
};

/// Runs the design chain of `problem` on `model`: builds its designer and law.
/// @throws ParameterError (component parameters), InvalidArgument, DesignError, CareError.
Design design_problem(const Problem& problem, const LinearModel& model);

/// The controller that flies `design` with the problem's law and smoothing.
/// @throws ParameterError, InvalidArgument.
std::unique_ptr<Controller> make_controller(const Problem& problem, const Design& design);

/// The command signals of `problem` for a plant whose tracked state is `state` (none without
/// a reference). @throws ParameterError for the signal's parameters.
std::vector<TrackedReference> make_references(const Problem& problem, Eigen::Index state);

/// What to keep of a flight.
enum class Log {
  kTrajectory,   ///< The trajectory log, as options.output_every says, and the metrics.
  kMetricsOnly,  ///< Only the metrics; no trajectory is allocated.
};

/// One design and flight.
struct Evaluation {
  Design design;
  SimulationResult result;
};

/// Applies `overrides`, designs and flies on `plant` (an instance from make_plant(), used by
/// one thread at a time). Plant failures and divergence are results (result.outcome).
/// @throws ParameterError, InvalidArgument, DesignError, CareError when the changed problem
///         cannot be designed.
Evaluation evaluate(const PreparedProblem& prepared, const Overrides& overrides, const Plant& plant,
                    Log log = Log::kMetricsOnly);

/// As above on the prepared problem's own plant instance (not for concurrent use).
Evaluation evaluate(const PreparedProblem& prepared, const Overrides& overrides,
                    Log log = Log::kMetricsOnly);

}  // namespace smc::study
