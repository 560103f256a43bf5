#pragma once
/// @file config_json.h
/// A configuration read and edited through JSON values, for callers that hold no TOML (the
/// Python bindings): Config::from_json() builds one, these set and query its keys.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <smc/compose/config.h>

namespace smc::compose {

/// `value` as a TOML value of a configuration (see Config::from_json()), wrapped in an array
/// of one element; `where` (a dotted key) names it in errors.
/// @throws ConfigError naming `where` for null or an integer beyond 64 bits.
toml::array json_to_toml(const nlohmann::json& value, const std::string& where);

/// Config::set() of `key` to the JSON `value`, `source` naming the origin in later errors.
/// @throws ConfigError as Config::set() and json_to_toml() do.
void set_json(Config& config, const std::string& key, const nlohmann::json& value,
              const std::string& source);

/// The keys of the table at dotted `key`, in order; none when `key` is absent or holds
/// something other than a table.
std::optional<std::vector<std::string>> table_keys(const Config& config, const std::string& key);

/// Whether the dotted `key` is present (as any value).
bool has_key(const Config& config, const std::string& key);

/// The string at dotted `key`; none when it is absent or not a string.
std::optional<std::string> string_at(const Config& config, const std::string& key);

}  // namespace smc::compose
