#include <smc/compose/config_json.h>

#include <smc/base/error.h>
#include <cstdint>
#include <limits>

namespace smc::compose {

namespace {

toml::table to_table(const nlohmann::json& object, const std::string& where);

void push(toml::array& array, const nlohmann::json& value, const std::string& where) {
  using T = nlohmann::json::value_t;
  switch (value.type()) {
    case T::boolean:
      array.push_back(value.get<bool>());
      return;
    case T::number_integer:
      array.push_back(value.get<std::int64_t>());
      return;
    case T::number_unsigned: {
      const std::uint64_t v = value.get<std::uint64_t>();
      if (v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
        throw ConfigError(where + ": the integer " + std::to_string(v) +
                          " does not fit in 64 bits");
      }
      array.push_back(static_cast<std::int64_t>(v));
      return;
    }
    case T::number_float:
      array.push_back(value.get<double>());
      return;
    case T::string:
      array.push_back(value.get<std::string>());
      return;
    case T::object:
      array.push_back(to_table(value, where));
      return;
    case T::array: {
      toml::array inner;
      std::size_t i = 0;
      for (const nlohmann::json& item : value) {
        push(inner, item, where + "[" + std::to_string(i++) + "]");
      }
      array.push_back(std::move(inner));
      return;
    }
    default:
      throw ConfigError(where + ": " + (value.is_null() ? "null" : "a binary value") +
                        " is not a configuration value; leave the key out instead");
  }
}

toml::table to_table(const nlohmann::json& object, const std::string& where) {
  toml::table table;
  for (const auto& [key, item] : object.items()) {
    toml::array one;
    push(one, item, where.empty() ? key : where + "." + key);
    table.insert_or_assign(key, std::move(*one.begin()));
  }
  return table;
}

const toml::node* node_at(const Config& config, const std::string& key) {
  return config.root().at_path(key).node();
}

}  // namespace

Config Config::from_json(const nlohmann::json& document, const std::string& source_name,
                         const std::filesystem::path& base_dir) {
  if (!document.is_object()) {
    throw ConfigError(source_name + ": a configuration is an object of sections (a dict), not a " +
                      document.type_name());
  }
  try {
    return from_table(to_table(document, ""), source_name, base_dir);
  } catch (const ConfigError& e) {
    throw ConfigError(source_name + ": " + e.what());
  }
}

toml::array json_to_toml(const nlohmann::json& value, const std::string& where) {
  toml::array one;
  push(one, value, where);
  return one;
}

void set_json(Config& config, const std::string& key, const nlohmann::json& value,
              const std::string& source) {
  const toml::array one = json_to_toml(value, key);
  config.set(key, *one.begin(), source);
}

std::optional<std::vector<std::string>> table_keys(const Config& config, const std::string& key) {
  const toml::node* node = node_at(config, key);
  if (node == nullptr || !node->is_table()) return std::nullopt;
  std::vector<std::string> keys;
  for (const auto& [name, item] : *node->as_table()) keys.emplace_back(name.str());
  return keys;
}

bool has_key(const Config& config, const std::string& key) {
  return node_at(config, key) != nullptr;
}

std::optional<std::string> string_at(const Config& config, const std::string& key) {
  const toml::node* node = node_at(config, key);
  if (node == nullptr) return std::nullopt;
  return node->value<std::string>();
}

}  // namespace smc::compose
