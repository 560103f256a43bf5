#include <smc/compose/truth_config.h>

#include <smc/compose/component_config.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>

namespace smc::compose {

namespace {

std::vector<std::string> names_of(const std::vector<ParameterSpec>& specs) {
  std::vector<std::string> out;
  for (const ParameterSpec& s : specs) out.push_back(s.name);
  return out;
}

// A refusal of the truth's parameters, located at the key it names (or the section).
[[noreturn]] void rethrow_at_truth(const std::string& what, const Section& truth) {
  if (const std::optional<std::string> key = truth.key_named_in(what)) {
    throw truth.error(*key, "the truth refuses it: " + what);
  }
  throw truth.error("the truth refuses these parameters: " + what);
}

}  // namespace

TruthPlant load_truth_plant(const Section& plant, const LoadedPlant& nominal) {
  TruthPlant out{nominal.plant, {}};
  if (!plant.has("truth")) return out;
  if (!plant.node("truth").is_table()) {
    throw plant.error("truth",
                      "must be a table of the parameters in which the truth differs from the "
                      "nominal model: write [plant.truth] with e.g. mass = 1.3");
  }
  const Section truth = plant.table("truth");
  const std::vector<ParameterSpec> specs = nominal.plant->parameters();
  const std::vector<std::string> names = names_of(specs);
  ParameterSet given = nominal.plant->parameter_values();
  for (const std::string& key : truth.keys()) {
    if (!position_of(names, key)) {
      throw UnknownKeyError(truth
                                .error(key, "'" + key + "' is not a parameter of plant '" +
                                                nominal.info.name + "'" + did_you_mean(key, names) +
                                                "; its parameters are: " + join(names))
                                .what());
    }
    ParameterValue value = to_parameter(truth, key);
    given.set(key, value);
    out.overrides.set(key, std::move(value));
  }
  if (out.overrides.values().empty()) return out;
  try {
    out.plant = nominal.make_configured(given);
  } catch (const ParameterError& e) {
    if (truth.has(e.parameter())) throw located(truth, e);
    rethrow_at_truth(e.what(), truth);
  } catch (const std::exception& e) {
    rethrow_at_truth(e.what(), truth);
  }
  const PlantInfo info = out.plant->info();
  if (info.state_names != nominal.info.state_names ||
      info.input_names != nominal.info.input_names) {
    throw truth.error(
        "gives the truth other states or inputs (" + join(info.state_names) + "; " +
        join(info.input_names) + ") than the nominal model (" + join(nominal.info.state_names) +
        "; " + join(nominal.info.input_names) +
        "): the controller designed on the nominal model could not fly it; keep the sizes and "
        "change only values");
  }
  return out;
}

std::string describe(StudyDesign design) {
  return design == StudyDesign::kNominal
             ? "designed once on the nominal model; the truth varies"
             : "redesigned on each perturbed model (the design knows the perturbation)";
}

std::string row_word(StudyDesign design) {
  return design == StudyDesign::kNominal ? "nominal" : "redesigned";
}

std::string study_key(const std::string& key, StudyDesign design) {
  static const std::string params = "plant.params.";
  if (design == StudyDesign::kNominal && key.rfind(params, 0) == 0) {
    return "plant.truth." + key.substr(params.size());
  }
  return key;
}

bool is_truth_key(const std::string& key) {
  return key.rfind("plant.truth.", 0) == 0;
}

void check_nominal_study(const Config& config, const std::vector<std::string>& keys,
                         StudyDesign design, const std::string& where) {
  if (design != StudyDesign::kNominal) return;
  if (!toml::at_path(config.root(), "uncertainty.from_truth").value_or(false)) return;
  for (const std::string& key : keys) {
    if (!is_truth_key(key)) continue;
    throw ConfigError(where + ": varies " + key +
                      " while [uncertainty] from_truth = true derives the design's rho from the "
                      "truth, so each flight's design would know its perturbation; give the "
                      "bounds as [uncertainty] delta_A/delta_B (smc design prints the from_truth "
                      "ones), or set redesign = true to study a design that follows the truth");
  }
}

}  // namespace smc::compose
