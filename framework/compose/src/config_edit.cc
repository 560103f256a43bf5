// The edits of a configuration: `--set` (apply_override, set, elements key[i][j]) and
// `--unset` (remove_key).

#include <smc/compose/config.h>
#include <smc/compose/value_text.h>

#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <sstream>

namespace smc::compose {

void Config::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set '" + assignment + "': expected key=value, e.g. --set reaching.rho=5");
  }
  std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  const std::string source = "--set " + assignment;
  const OverrideValue parsed = read_override_value(value, source);
  set(key, parsed.node(), source);
  if (!parsed.given.empty()) given_[key] = parsed.given;
}

namespace {

// The dot-separated parts of `key`, none empty.
std::vector<std::string> key_parts(const std::string& key, const std::string& source) {
  std::vector<std::string> parts;
  std::stringstream ks(key);
  for (std::string part; std::getline(ks, part, '.');) {
    if (part.empty()) throw ConfigError(source + ": empty component in key '" + key + "'");
    parts.push_back(part);
  }
  if (parts.empty()) throw ConfigError(source + ": give a key");
  return parts;
}

// "name[i][j]" → name and its indices.
std::pair<std::string, std::vector<std::size_t>> split_indices(const std::string& part,
                                                               const std::string& source) {
  std::string name = part;
  std::vector<std::size_t> index;
  while (!name.empty() && name.back() == ']') {
    const std::size_t open = name.rfind('[');
    const std::string digits =
        open == std::string::npos ? "" : name.substr(open + 1, name.size() - open - 2);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
        digits.size() > 9) {
      throw ConfigError(source + ": '" + part +
                        "' is not name[index]; an element is written like reaching.lambda[0] "
                        "or surface.Q[1][1]");
    }
    index.insert(index.begin(), static_cast<std::size_t>(std::stoul(digits)));
    name.erase(open);
  }
  return {name, index};
}

// The table that holds the last part of `key`, missing tables created on the way.
toml::table* parent_table(toml::table& root, const std::vector<std::string>& parts,
                          const std::string& key, const std::string& source) {
  toml::table* table = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const auto [name, index] = split_indices(parts[i], source);
    toml::node* child = table->get(name);
    if (child == nullptr && index.empty()) {
      table->insert(name, toml::table{});
      child = table->get(name);
    }
    // A table inside an array of tables: tune.variables[1].max.
    for (const std::size_t at : index) {
      toml::array* array = child == nullptr ? nullptr : child->as_array();
      if (array == nullptr || at >= array->size()) {
        throw ConfigError(
            source + ": '" + parts[i] + "' does not exist" +
            (array != nullptr
                 ? " (" + plural(static_cast<long long>(array->size()), "entry") + ", from 0)"
                 : std::string()) +
            ", so '" + key + "' cannot be set");
      }
      child = array->get(at);
    }
    if (!child->is_table()) {
      throw ConfigError(source + ": '" + parts[i] + "' is not a table, so '" + key +
                        "' cannot be set");
    }
    table = child->as_table();
  }
  return table;
}

// Sets the element `index` of the array `last` of `table`: name[i], or name[i][j] (a row of a
// matrix, then its entry).
void set_array_element(const toml::table& root, toml::table& table,
                       const std::vector<std::string>& parts, const std::string& key,
                       const std::string& last, const std::vector<std::size_t>& index,
                       const toml::node& value, const std::string& source) {
  const std::string whole = key.substr(0, key.size() - (parts.back().size() - last.size()));
  toml::node* node = last.empty() ? nullptr : table.get(last);
  // An element of a truth parameter starts from the nominal's value: plant.truth.A[0][0] with
  // no plant.truth.A copies plant.params.A first.
  if (node == nullptr && parts.size() == 3 && parts[0] == "plant" && parts[1] == "truth") {
    if (const toml::node* nominal = toml::at_path(root, "plant.params." + last).node()) {
      table.insert(last, *nominal);
      node = table.get(last);
    }
  }
  for (std::size_t level = 0; level < index.size(); ++level) {
    toml::array* array = node == nullptr ? nullptr : node->as_array();
    if (array == nullptr) {
      throw ConfigError(source + ": '" + whole + "' is " +
                        (node == nullptr ? "not in the configuration"
                                         : "not an array" + std::string(level ? " of rows" : "")) +
                        ", so an element of it cannot be set; give the whole " + whole);
    }
    if (index[level] >= array->size()) {
      throw ConfigError(source + ": index " + std::to_string(index[level]) +
                        " is past the end of " + whole + " (" +
                        plural(static_cast<long long>(array->size()), "entry") + ", from 0)");
    }
    node = array->get(index[level]);
  }
  if (node->is_array() || node->is_table()) {
    throw ConfigError(source + ": " + key + " is itself an array; index down to one number");
  }
  // Replace the element in its array (a node cannot be assigned across types in place).
  toml::node* parent = table.get(last);
  for (std::size_t level = 0; level + 1 < index.size(); ++level) {
    parent = parent->as_array()->get(index[level]);
  }
  toml::array& row = *parent->as_array();
  row.replace(row.begin() + static_cast<std::ptrdiff_t>(index.back()), value);
}

}  // namespace

void Config::set(const std::string& key, const toml::node& value, const std::string& source) {
  given_.erase(key);
  const std::vector<std::string> parts = key_parts(key, source);
  toml::table* table = parent_table(root_, parts, key, source);
  const auto [last, index] = split_indices(parts.back(), source);
  if (index.empty()) {
    table->insert_or_assign(parts.back(), value);
  } else {
    set_array_element(root_, *table, parts, key, last, index, value, source);
  }
  overrides_[key] = source;
}

namespace {

// Every dotted key of a table, tables included.
void dotted_keys(const toml::table& table, const std::string& prefix,
                 std::vector<std::string>& out) {
  for (const auto& [k, v] : table) {
    const std::string key = prefix + std::string(k.str());
    out.push_back(key);
    if (v.is_table()) dotted_keys(*v.as_table(), key + ".", out);
  }
}

}  // namespace

void Config::remove_key(const std::string& key) {
  const std::string source = "--unset " + key;
  toml::table* table = &root_;
  std::stringstream ks(key);
  std::vector<std::string> parts;
  for (std::string part; std::getline(ks, part, '.');) parts.push_back(part);
  toml::node* node = nullptr;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    node = table == nullptr ? nullptr : table->get(parts[i]);
    if (node == nullptr) break;
    if (i + 1 < parts.size()) table = node->as_table();
  }
  if (parts.empty() || node == nullptr) {
    std::vector<std::string> keys;
    dotted_keys(root_, "", keys);
    throw UnknownKeyError(source + ": the configuration (" + source_ + ") has no key '" + key +
                          "'" + did_you_mean(key, keys));
  }
  table->erase(parts.back());
  overrides_[key] = source;
  given_.erase(key);
}

}  // namespace smc::compose
