#include <smc/compose/component_config.h>

#include <smc/base/format.h>
#include <algorithm>
#include <complex>

namespace smc::compose {

namespace {

// [re, im] pairs and real numbers: [-2.0, [-1.0, 1.0]].
Eigen::VectorXcd complex_list(const Section& s, const std::string& key) {
  const toml::array* list = s.node(key).as_array();
  if (list == nullptr || list->empty()) {
    throw s.error(key, "must be a non-empty array of real numbers and [re, im] pairs");
  }
  Eigen::VectorXcd out(static_cast<Eigen::Index>(list->size()));
  Eigen::Index i = 0;
  for (const toml::node& item : *list) {
    if (item.is_number()) {
      out(i++) = {*item.value<double>(), 0.0};
      continue;
    }
    const toml::array* pair = item.as_array();
    if (pair == nullptr || pair->size() != 2 || !(*pair)[0].is_number() ||
        !(*pair)[1].is_number()) {
      throw ConfigError(location_of(item, s.location(key).source).str() + ": " + s.dotted(key) +
                        ": each entry is a number (a real value) or [re, im] (re ± j·im)");
    }
    out(i++) = {*(*pair)[0].value<double>(), *(*pair)[1].value<double>()};
  }
  return out;
}

void check_numbers(const Section& s, const std::string& key, const ParameterValue& value) {
  const std::string refusal = magnitude_refusal(value);
  if (!refusal.empty()) throw s.error(key, refusal);
}

}  // namespace

ParameterSet read_parameters(const Section& section, const ComponentInfo& info,
                             const std::vector<std::string>& reserved) {
  std::vector<std::string> allowed = reserved;
  for (const ParameterSpec& spec : info.parameters) allowed.push_back(spec.name);
  section.allow_only(allowed);
  ParameterSet set;
  for (const ParameterSpec& spec : info.parameters) {
    if (!section.has(spec.name)) continue;
    ParameterValue value = spec.kind == ParameterKind::kComplexVector
                               ? ParameterValue(complex_list(section, spec.name))
                               : to_parameter(section, spec.name);
    check_numbers(section, spec.name, value);
    set.set(spec.name, std::move(value));
  }
  return set;
}

ConfigError located(const Section& section, const ParameterError& error) {
  // A value of the wrong kind: say what the user wrote (a word, nothing, a quoted number), not
  // the kind it became.
  const auto* kind = dynamic_cast<const ParameterKindError*>(&error);
  if (kind != nullptr && section.has(error.parameter())) {
    return section.error(error.parameter(),
                         kind->requirement() + ", got " + section.describe(error.parameter()));
  }
  // A parameter the defaults need, in a section the file does not have: say that the section
  // is missing, since the user never chose the component that asks.
  if (!section.present() && !section.name().empty()) {
    return section.error(error.parameter(), "[" + section.name() + "] is missing, and " +
                                                error.detail() + "; add [" + section.name() +
                                                "] with it");
  }
  return section.error(error.parameter(), error.detail());
}

}  // namespace smc::compose
