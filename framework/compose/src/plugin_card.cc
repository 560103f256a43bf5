#include <smc/compose/plugin_card.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <cmath>

#include <smc/compose/json_values.h>

namespace smc::compose {

namespace {

// ±inf limits are "none" (JSON has no infinity).
nlohmann::json limit_json(const std::vector<double>& limits, std::size_t j) {
  if (j >= limits.size() || !std::isfinite(limits[j])) return nullptr;
  return limits[j];
}

std::string text(const nlohmann::json& value) {
  if (value.is_null()) return "-";
  if (value.is_number()) return format_number(value.get<double>());
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

}  // namespace

nlohmann::json plugin_card_json(const std::string& ref, const PluginSearchPath& path) {
  const std::filesystem::path library = resolve_plugin(ref, path);
  nlohmann::json card;
  nlohmann::json params = nlohmann::json::array();
  for (const ParameterSpec& spec : plugin_parameters(library)) {
    params.push_back(parameter_spec_json(spec));
  }
  card["parameters"] = params;
  try {
    const LoadedPlant loaded = load_plant_library(library, {});
    const PlantInfo& info = loaded.info;
    const OperatingPoint op = loaded.plant->operating_point();
    card["name"] = info.name;
    card["version"] = info.version;
    card["description"] = info.description;
    card["path"] = loaded.path.string();
    card["configured"] = true;
    card["linear_model_is_jacobian"] = info.linear_model_is_jacobian;
    nlohmann::json states = nlohmann::json::array(), inputs = nlohmann::json::array();
    for (std::size_t i = 0; i < info.state_names.size(); ++i) {
      states.push_back({{"name", info.state_names[i]},
                        {"unit", i < info.state_units.size() ? info.state_units[i] : ""},
                        {"operating_point", op.x(static_cast<Eigen::Index>(i))}});
    }
    for (std::size_t j = 0; j < info.input_names.size(); ++j) {
      inputs.push_back({{"name", info.input_names[j]},
                        {"unit", j < info.input_units.size() ? info.input_units[j] : ""},
                        {"min", limit_json(info.input_min, j)},
                        {"max", limit_json(info.input_max, j)},
                        {"operating_point", op.u(static_cast<Eigen::Index>(j))}});
    }
    card["states"] = states;
    card["inputs"] = inputs;
  } catch (const InvalidArgument& e) {
    // A required parameter without a default: the states depend on it.
    card["name"] = library.stem().string();
    card["path"] = std::filesystem::canonical(library).string();
    card["configured"] = false;
    card["needs"] = e.what();
  }
  return card;
}

void print_plugin_card(std::ostream& out, const nlohmann::json& c) {
  out << c["name"].get<std::string>();
  if (c.contains("version")) out << " " << c["version"].get<std::string>();
  out << "  (" << c["path"].get<std::string>() << ")\n";
  if (c.contains("description")) out << "  " << c["description"].get<std::string>() << "\n";
  out << "\nParameters ([plant.params] in a configuration)\n";
  if (c["parameters"].empty()) out << "  none\n";
  // A column `width` wide, and at least one space after a longer text.
  const auto col = [](const std::string& t, std::size_t width) {
    return t + std::string(t.size() < width ? width - t.size() : 1, ' ');
  };
  const auto unit = [&](const nlohmann::json& j) {
    return text(j["unit"].get<std::string>().empty() ? nlohmann::json() : j["unit"]);
  };
  for (const auto& p : c["parameters"]) {
    const std::string fallback =
        p["required"].get<bool>() ? "required" : "default " + text(p["default"]);
    out << "  " << col(p["name"].get<std::string>(), 20) << col(p["kind"].get<std::string>(), 15)
        << col(fallback, 22) << col(unit(p), 8) << p["description"].get<std::string>() << "\n";
  }
  if (!c["configured"].get<bool>()) {
    out << "\nIts states and inputs come from its parameters: " << c["needs"].get<std::string>()
        << "\n";
    return;
  }
  out << "\nStates (operating point)\n";
  for (const auto& s : c["states"]) {
    out << "  " << col(s["name"].get<std::string>(), 20) << col(unit(s), 10)
        << text(s["operating_point"]) << "\n";
  }
  out << "\nInputs (limits, operating point)\n";
  for (const auto& u : c["inputs"]) {
    const std::string limits =
        u["min"].is_null() && u["max"].is_null()
            ? std::string("no limits")
            : "[" + (u["min"].is_null() ? std::string("-inf") : text(u["min"])) + ", " +
                  (u["max"].is_null() ? std::string("inf") : text(u["max"])) + "]";
    out << "  " << col(u["name"].get<std::string>(), 20) << col(unit(u), 10) << col(limits, 26)
        << text(u["operating_point"]) << "\n";
  }
  out << "\nLinear model: "
      << (c["linear_model_is_jacobian"].get<bool>()
              ? "the exact Jacobian of the derivatives at the operating point"
              : "nominal (it may leave effects of the derivatives out on purpose)")
      << "\n";
}

}  // namespace smc::compose
