#include <smc/compose/components_report.h>

#include <smc/base/format.h>
#include <smc/core/reaching_law.h>
#include <smc/core/reference.h>
#include <smc/core/simulation.h>
#include <smc/core/smoothing.h>
#include <smc/designers/designers.h>
#include <iomanip>

#include <smc/compose/json_values.h>

namespace smc::compose {

namespace {

// One family as the configuration sees it.
struct Family {
  const char* title;
  const char* section;  // Where its members are chosen and configured.
  const char* key;      // The key that names the member.
  const char* fallback;
  std::vector<const ComponentInfo*> members;
};

template <typename Entry>
std::vector<const ComponentInfo*> infos(const std::vector<Entry>& family) {
  std::vector<const ComponentInfo*> out;
  for (const Entry& e : family) out.push_back(&e.info);
  return out;
}

std::vector<Family> families() {
  return {
      {"Surface designers", "surface", "designer", kDefaultDesigner, infos(surface_designers())},
      {"Reaching laws", "reaching", "law", kDefaultReachingLaw, infos(reaching_laws())},
      {"Smoothing schemes", "smoothing", "kind", kDefaultSmoothing, infos(smoothings())},
      {"Reference signals", "reference", "kind", "", infos(references())},
      {"Integrators", "simulation", "integrator", kDefaultIntegrator, infos(integrators())},
  };
}

std::string kinds(const ParameterSpec& p) {
  std::string out = to_string(p.kind);
  for (ParameterKind k : p.also_accepts) out += std::string(" | ") + to_string(k);
  return out;
}

std::string default_text(const ParameterSpec& p) {
  if (!p.default_value) return p.optional ? "optional" : "required";
  const nlohmann::json j = parameter_json(*p.default_value);
  return "default " + (j.is_number() ? format_number(j.get<double>()) : j.dump());
}

}  // namespace

nlohmann::json components_json() {
  nlohmann::json out = {{"families", nlohmann::json::array()}};
  for (const Family& f : families()) {
    nlohmann::json members = nlohmann::json::array();
    for (const ComponentInfo* info : f.members) {
      nlohmann::json params = nlohmann::json::array();
      for (const ParameterSpec& p : info->parameters) params.push_back(parameter_spec_json(p));
      members.push_back({{"name", info->name}, {"summary", info->summary}, {"parameters", params}});
    }
    out["families"].push_back({{"family", f.title},
                               {"section", f.section},
                               {"key", f.key},
                               {"default", f.fallback},
                               {"members", members}});
  }
  return out;
}

void print_components(std::ostream& out) {
  bool first = true;
  for (const Family& f : families()) {
    out << (first ? "" : "\n") << f.title << ": [" << f.section << "] " << f.key << " = \"...\"";
    if (*f.fallback != '\0') out << " (default \"" << f.fallback << "\")";
    out << "\n";
    first = false;
    for (const ComponentInfo* info : f.members) {
      out << "  " << std::left << std::setw(20) << info->name << info->summary << "\n";
      for (const ParameterSpec& p : info->parameters) {
        out << "      " << std::setw(14) << p.name << std::setw(34) << kinds(p) << std::setw(22)
            << default_text(p) << p.description << (p.unit.empty() ? "" : " [" + p.unit + "]")
            << "\n";
      }
    }
    out << std::right;
  }
  out << "\nEach parameter is a key of the member's section; see docs/configuration.md.\n";
}

}  // namespace smc::compose
