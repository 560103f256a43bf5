#include <smc/report/plugins_report.h>

#include <smc/base/error.h>
#include <iomanip>

namespace smc::report {

using namespace smc::compose;

nlohmann::json plugins_json(const std::vector<PluginListing>& listing,
                            const PluginSearchPath& path) {
  nlohmann::json j;
  nlohmann::json folders = nlohmann::json::array();
  for (const auto& f : path.folders) folders.push_back(f.string());
  j["search_path"] = folders;
  j["plugins"] = nlohmann::json::array();
  for (const auto& p : listing) {
    nlohmann::json e = {{"path", p.path.string()}};
    if (p.info) {
      e["name"] = p.info->name;
      e["version"] = p.info->version;
      e["description"] = p.info->description;
      e["states"] = p.states;
      e["inputs"] = p.inputs;
    } else {
      e["error"] = p.error;
    }
    j["plugins"].push_back(e);
  }
  return j;
}

void print_plugins(std::ostream& out, const std::vector<PluginListing>& listing,
                   const PluginSearchPath& path) {
  out << "Plugin search path (first match wins):\n";
  for (const auto& f : path.folders) out << "  " << f.string() << "\n";
  out << "\n";
  if (listing.empty()) {
    out << "No plant plugins found. Put <name>.so in a folder above or set SMC_PLUGIN_PATH.\n";
    return;
  }
  out << std::left << std::setw(24) << "NAME" << std::setw(10) << "VERSION" << std::setw(8)
      << "STATES" << std::setw(8) << "INPUTS"
      << "PATH\n";
  for (const auto& p : listing) {
    if (p.info) {
      const auto dim = [](long v) { return v < 0 ? std::string("param") : std::to_string(v); };
      out << std::setw(24) << p.info->name << std::setw(10) << p.info->version << std::setw(8)
          << dim(p.states) << std::setw(8) << dim(p.inputs) << p.path.string() << "\n";
    } else {
      out << std::setw(24) << p.path.stem().string() << "BROKEN: " << p.error << "\n";
    }
  }
  out << std::right;
}

PlantCheckReport check_plugin_ref(const std::string& ref, const PluginSearchPath& path) {
  try {
    return check_plugin_isolated(resolve_plugin(ref, path));
  } catch (const PluginError& e) {
    PlantCheckReport report;
    report.path = ref;
    report.items.push_back({PlantCheckItem::Level::kFailure, "load", e.what()});
    return report;
  }
}

nlohmann::json check_report_json(const PlantCheckReport& report) {
  nlohmann::json items = nlohmann::json::array();
  for (const auto& item : report.items) {
    const char* level = item.level == PlantCheckItem::Level::kPass      ? "pass"
                        : item.level == PlantCheckItem::Level::kWarning ? "warning"
                                                                        : "failure";
    items.push_back({{"level", level}, {"check", item.check}, {"detail", item.detail}});
  }
  return {{"path", report.path.string()},
          {"plant", report.plant},
          {"passed", report.passed()},
          {"items", items}};
}

}  // namespace smc::report
