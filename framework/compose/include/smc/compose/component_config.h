#pragma once
/// @file component_config.h
/// The one adapter from a TOML table to a component: its keys become the component's
/// ParameterSet (converted by the kinds the component declares), and a ParameterError from the
/// component is reported at the file, line and column of the parameter it names.

#include <smc/core/component.h>
#include <string>
#include <vector>

#include <smc/compose/config.h>

namespace smc::compose {

/// The keys of `section` other than `reserved`, read as the parameters of `info`. A key that is
/// neither is refused with the nearest name; numbers beyond kMaxGain are refused.
/// @throws ConfigError naming the key, its location and the fix.
ParameterSet read_parameters(const Section& section, const ComponentInfo& info,
                             const std::vector<std::string>& reserved);

/// A component's error, located at the key of the parameter it names; a ParameterKindError
/// says what that key gave (Section::describe).
ConfigError located(const Section& section, const ParameterError& error);

/// The member of `family` named by `section.key` (or `fallback` when the key is absent).
/// @throws ConfigError at the key for an unknown name, with the nearest one and the list.
template <typename Entry>
const Entry& find_configured(const Section& section, const std::string& key,
                             const std::string& fallback, const std::vector<Entry>& family,
                             const std::string& what) {
  const std::string name = section.string_or(key, fallback);
  for (const Entry& e : family) {
    if (e.info.name == name) return e;
  }
  throw section.error(key, unknown_component_message(what, name, component_names(family)));
}

/// Reads the parameters of `entry` from `section` and builds it with `context`.
/// @throws ConfigError located at the offending key.
template <typename Entry, typename... Context>
auto build_configured(const Section& section, const Entry& entry,
                      const std::vector<std::string>& reserved, Context&&... context) {
  const ParameterSet given = read_parameters(section, entry.info, reserved);
  try {
    return entry.build(given, std::forward<Context>(context)...);
  } catch (const ParameterError& e) {
    throw located(section, e);
  }
}

}  // namespace smc::compose
