#include <smc/report/plugin_card.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <algorithm>
#include <cmath>

#include <smc/output/json_values.h>

namespace smc::report {

using namespace smc::compose;
using namespace smc::output;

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
  // Columns as wide as their widest entry and two spaces, counted in characters (a unit such
  // as "N·m" has more bytes than characters), at least `least` wide.
  const auto chars = [](const std::string& t) {
    return static_cast<std::size_t>(
        std::count_if(t.begin(), t.end(), [](char ch) { return (ch & 0xC0) != 0x80; }));
  };
  const auto col = [&](const std::string& t, std::size_t width) {
    return t + std::string(width > chars(t) ? width - chars(t) : 1, ' ');
  };
  const auto unit = [&](const nlohmann::json& j) {
    return text(j["unit"].get<std::string>().empty() ? nlohmann::json() : j["unit"]);
  };
  const auto fallback = [&](const nlohmann::json& p) {
    return p["required"].get<bool>() ? std::string("required") : "default " + text(p["default"]);
  };
  const auto widest = [&](const nlohmann::json& rows, std::size_t least, auto&& field) {
    std::size_t w = least;
    for (const auto& r : rows) w = std::max(w, chars(field(r)) + 2);
    return w;
  };
  const auto name_of = [](const nlohmann::json& j) { return j["name"].get<std::string>(); };
  const nlohmann::json none = nlohmann::json::array();
  const nlohmann::json& states = c.contains("states") ? c["states"] : none;
  const nlohmann::json& inputs = c.contains("inputs") ? c["inputs"] : none;
  // The name and unit columns line up across the three tables.
  const std::size_t name_width =
      std::max({widest(c["parameters"], 20, name_of), widest(states, 20, name_of),
                widest(inputs, 20, name_of)});
  const std::size_t unit_width = std::max(
      {widest(c["parameters"], 8, unit), widest(states, 10, unit), widest(inputs, 10, unit)});
  const std::size_t kind_width = widest(
      c["parameters"], 15, [](const nlohmann::json& p) { return p["kind"].get<std::string>(); });
  const std::size_t default_width = widest(c["parameters"], 22, fallback);
  for (const auto& p : c["parameters"]) {
    out << "  " << col(name_of(p), name_width) << col(p["kind"].get<std::string>(), kind_width)
        << col(fallback(p), default_width) << col(unit(p), unit_width)
        << p["description"].get<std::string>() << "\n";
  }
  if (!c["configured"].get<bool>()) {
    out << "\nIts states and inputs come from its parameters: " << c["needs"].get<std::string>()
        << "\n";
    return;
  }
  out << "\nStates (operating point)\n";
  for (const auto& s : c["states"]) {
    out << "  " << col(name_of(s), name_width) << col(unit(s), unit_width)
        << text(s["operating_point"]) << "\n";
  }
  out << "\nInputs (limits, operating point)\n";
  for (const auto& u : c["inputs"]) {
    const std::string limits =
        u["min"].is_null() && u["max"].is_null()
            ? std::string("no limits")
            : "[" + (u["min"].is_null() ? std::string("-inf") : text(u["min"])) + ", " +
                  (u["max"].is_null() ? std::string("inf") : text(u["max"])) + "]";
    out << "  " << col(name_of(u), name_width) << col(unit(u), unit_width) << col(limits, 26)
        << text(u["operating_point"]) << "\n";
  }
  out << "\nLinear model: "
      << (c["linear_model_is_jacobian"].get<bool>()
              ? "the exact Jacobian of the derivatives at the operating point"
              : "nominal (it may leave effects of the derivatives out on purpose)")
      << "\n";
}

}  // namespace smc::report
