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

namespace {

// Columns as wide as their widest entry and two spaces, counted in characters (a unit such
// as "N·m" has more bytes than characters), at least `least` wide.
std::size_t card_chars(const std::string& t) {
  return static_cast<std::size_t>(
      std::count_if(t.begin(), t.end(), [](char ch) { return (ch & 0xC0) != 0x80; }));
}

std::string card_col(const std::string& t, std::size_t width) {
  return t + std::string(width > card_chars(t) ? width - card_chars(t) : 1, ' ');
}

std::string card_unit(const nlohmann::json& j) {
  return text(j["unit"].get<std::string>().empty() ? nlohmann::json() : j["unit"]);
}

std::string card_fallback(const nlohmann::json& p) {
  return p["required"].get<bool>() ? std::string("required") : "default " + text(p["default"]);
}

std::string card_name(const nlohmann::json& j) {
  return j["name"].get<std::string>();
}

template <typename Field>
std::size_t card_widest(const nlohmann::json& rows, std::size_t least, Field&& field) {
  std::size_t w = least;
  for (const auto& r : rows) w = std::max(w, card_chars(field(r)) + 2);
  return w;
}

// The widths of the card's columns; the name and unit columns line up across the three tables.
struct CardWidths {
  std::size_t name, unit, kind, fallback;
};

CardWidths card_widths(const nlohmann::json& c) {
  const nlohmann::json none = nlohmann::json::array();
  const nlohmann::json& states = c.contains("states") ? c["states"] : none;
  const nlohmann::json& inputs = c.contains("inputs") ? c["inputs"] : none;
  CardWidths w;
  w.name = std::max({card_widest(c["parameters"], 20, card_name),
                     card_widest(states, 20, card_name), card_widest(inputs, 20, card_name)});
  w.unit = std::max({card_widest(c["parameters"], 8, card_unit), card_widest(states, 10, card_unit),
                     card_widest(inputs, 10, card_unit)});
  w.kind = card_widest(c["parameters"], 15,
                       [](const nlohmann::json& p) { return p["kind"].get<std::string>(); });
  w.fallback = card_widest(c["parameters"], 22, card_fallback);
  return w;
}

// The states and inputs tables, and what the linear model is.
void print_card_signals(std::ostream& out, const nlohmann::json& c, const CardWidths& w) {
  out << "\nStates (operating point)\n";
  for (const auto& s : c["states"]) {
    out << "  " << card_col(card_name(s), w.name) << card_col(card_unit(s), w.unit)
        << text(s["operating_point"]) << "\n";
  }
  out << "\nInputs (limits, operating point)\n";
  for (const auto& u : c["inputs"]) {
    const std::string limits =
        u["min"].is_null() && u["max"].is_null()
            ? std::string("no limits")
            : "[" + (u["min"].is_null() ? std::string("-inf") : text(u["min"])) + ", " +
                  (u["max"].is_null() ? std::string("inf") : text(u["max"])) + "]";
    out << "  " << card_col(card_name(u), w.name) << card_col(card_unit(u), w.unit)
        << card_col(limits, 26) << text(u["operating_point"]) << "\n";
  }
  out << "\nLinear model: "
      << (c["linear_model_is_jacobian"].get<bool>()
              ? "the exact Jacobian of the derivatives at the operating point"
              : "nominal (it may leave effects of the derivatives out on purpose)")
      << "\n";
}

}  // namespace

void print_plugin_card(std::ostream& out, const nlohmann::json& c) {
  out << c["name"].get<std::string>();
  if (c.contains("version")) out << " " << c["version"].get<std::string>();
  out << "  (" << c["path"].get<std::string>() << ")\n";
  if (c.contains("description")) out << "  " << c["description"].get<std::string>() << "\n";
  out << "\nParameters ([plant.params] in a configuration)\n";
  if (c["parameters"].empty()) out << "  none\n";
  const CardWidths w = card_widths(c);
  for (const auto& p : c["parameters"]) {
    out << "  " << card_col(card_name(p), w.name) << card_col(p["kind"].get<std::string>(), w.kind)
        << card_col(card_fallback(p), w.fallback) << card_col(card_unit(p), w.unit)
        << p["description"].get<std::string>() << "\n";
  }
  if (!c["configured"].get<bool>()) {
    out << "\nIts states and inputs come from its parameters: " << c["needs"].get<std::string>()
        << "\n";
    return;
  }
  print_card_signals(out, c, w);
}

}  // namespace smc::report
