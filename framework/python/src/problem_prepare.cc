// A dict's problem prepared: its plant loaded, its operating point and initial state set, and
// every refusal of the study located at the dict's key.

#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <smc/plugin_loader.h>
#include <smc/process_plants.h>
#include <filesystem>

#include "config_input.h"
#include "convert.h"
#include "problem_input.h"

namespace smc::python {

namespace {

// The section of the dict that gave the value `error` names: by the component it names.
std::string section_of(const study::Problem& problem, const std::string& component) {
  if (component == problem.designer.name || component == "surface") return "surface";
  if (component == problem.law.name || component == "reaching") return "reaching";
  if (component == problem.smoothing.name || component == "smoothing") return "smoothing";
  if (problem.reference && component == problem.reference->name) return "reference";
  return "simulation";
}

}  // namespace

void locate_study_errors(const study::Problem& problem, const std::function<void()>& call) {
  const std::string source = std::string(kDictSource) + ": ";
  try {
    call();
  } catch (const UnknownParameterError& e) {
    throw UnknownKeyError(source + dotted(section_of(problem, e.component()), e.parameter()) +
                          ": " + e.detail());
  } catch (const ParameterError& e) {
    throw ConfigError(source + dotted(section_of(problem, e.component()), e.parameter()) + ": " +
                      e.detail());
  } catch (const CareError& e) {
    throw CareError(e.kind(), source + "[surface]: " + e.what());
  } catch (const DesignError& e) {
    throw DesignError(source + "[surface]: " + e.what());
  } catch (const PluginError&) {
    throw;
  } catch (const InvalidArgument& e) {
    const std::string what = e.what();
    // The core names simulation, settling and metric options by their dotted keys.
    if (what.rfind("simulation.", 0) == 0 || what.rfind("settling.", 0) == 0 ||
        what.rfind("metrics.", 0) == 0) {
      throw ConfigError(source + what);
    }
    if (what.find("tracked output") != std::string::npos) {
      throw ConfigError(source + "reference.output: " + what);
    }
    throw ConfigError(source + what);
  }
}

study::PreparedProblem prepare_dict_problem(const DictProblem& input, bool simulate) {
  const std::string source = std::string(kDictSource) + ": ";
  LoadedPlant plant;
  try {
    if (is_process_reference(input.plugin)) {
      plant = load_process_plant(input.plugin, input.plant_params);
    } else {
      std::string reference = input.plugin;
      if (is_explicit_path(reference) && std::filesystem::path(reference).is_relative()) {
        reference = (working_directory() / reference).string();
      }
      plant = load_plant_shared(resolve_plugin(reference, search_path()), input.plant_params);
    }
  } catch (const PluginError& e) {
    const bool refused = e.kind() == PluginError::Kind::kFactoryThrew;
    throw PluginError(e.kind(),
                      source + (refused ? "plant.params: " : "plant.plugin: ") + e.what());
  } catch (const UnknownParameterError& e) {
    throw UnknownKeyError(source + "plant.params." + e.parameter() + ": " + e.detail());
  } catch (const ParameterError& e) {
    throw ConfigError(source + "plant.params." + e.parameter() + ": " + e.detail());
  } catch (const InvalidArgument& e) {
    throw ConfigError(source + "plant.params: " + e.what());
  }
  study::Problem problem = input.problem;
  problem.metrics.spectral_run = simulate;  // One run reports every metric, as `smc simulate`.
  const std::vector<std::string>& states = plant.info.state_names;
  const OperatingPoint op = plant.plant->operating_point();
  problem.simulation.x_op = op.x;
  problem.simulation.u_op = op.u;
  problem.simulation.x0 = op.x;
  for (const auto& [name, value] : input.initial_state) {
    const std::optional<std::size_t> i = position_of(states, name);
    if (!i) {
      throw ConfigError(source + "simulation.initial_state." + name + ": " +
                        no_such_name("state", name, states));
    }
    problem.simulation.x0(static_cast<Eigen::Index>(*i)) = value;
  }
  if (problem.uncertainty) {
    const auto n = static_cast<Eigen::Index>(states.size());
    const auto m = static_cast<Eigen::Index>(plant.info.input_names.size());
    const UncertaintyBounds& b = *problem.uncertainty;
    const auto check = [&](const char* key, const std::optional<Eigen::MatrixXd>& M,
                           Eigen::Index rows, Eigen::Index cols) {
      if (M && (M->rows() != rows || (cols > 0 && M->cols() != cols))) {
        throw ConfigError(source + "uncertainty." + key + ": must be " + std::to_string(rows) +
                          "x" + (cols > 0 ? std::to_string(cols) : std::string("l")) + ", got " +
                          std::to_string(M->rows()) + "x" + std::to_string(M->cols()));
      }
    };
    check("delta_A", b.delta_A, n, n);
    check("delta_B", b.delta_B, n, m);
    check("C", b.C, n, 0);
  }
  std::optional<study::PreparedProblem> prepared;
  locate_study_errors(problem, [&] { prepared.emplace(std::move(plant), problem); });
  return std::move(*prepared);
}

}  // namespace smc::python
