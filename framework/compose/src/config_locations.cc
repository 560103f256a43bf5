// Where a configuration value came from and what it is, for messages: Section::location,
// Section::error (which follows a value to the --set that gave it), Section::describe.

#include <smc/compose/config.h>
#include <smc/compose/value_text.h>

namespace smc::compose {

namespace {

// Where `text` names `word` as a whole word (not inside a longer name: "dt" is named in
// "steps dt = 0.0007", not in "width"); npos when it does not.
std::size_t word_position(const std::string& text, const std::string& word) {
  const auto is_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  };
  if (word.empty()) return std::string::npos;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    const std::size_t end = at + word.size();
    if ((at == 0 || !is_name(text[at - 1])) && (end == text.size() || !is_name(text[end]))) {
      return at;
    }
  }
  return std::string::npos;
}

// The --set of `key` (dotted), or of an element of it (key[i], key[i][j]); null when none.
const std::string* override_of(const std::map<std::string, std::string>* overrides,
                               const std::string& key) {
  if (overrides == nullptr) return nullptr;
  const auto it = overrides->find(key);
  if (it != overrides->end()) return &it->second;
  const std::string element = key + "[";
  for (auto e = overrides->lower_bound(element);
       e != overrides->end() && e->first.compare(0, element.size(), element) == 0; ++e) {
    if (e->first.find('.', element.size()) == std::string::npos) return &e->second;
  }
  // A table set whole (a keyword argument reaching={"rho": 5}, --set 'reaching={rho=5}').
  for (std::size_t dot = key.rfind('.'); dot != std::string::npos && dot > 0;
       dot = key.rfind('.', dot - 1)) {
    const auto whole = overrides->find(key.substr(0, dot));
    if (whole != overrides->end()) return &whole->second;
  }
  return nullptr;
}

// Whether `text` refers to the key `key`: a name with '_' or a digit (t_final, k1) as a whole
// word; a plain word (dt, value) only as "key =", "section.key" or 'key', not as English.
bool refers_to(const std::string& text, const std::string& key) {
  const bool identifier = key.find_first_of("_0123456789") != std::string::npos;
  for (std::size_t from = 0;;) {
    const std::size_t at = word_position(text.substr(from), key);
    if (at == std::string::npos) return false;
    const std::size_t begin = from + at;
    const std::size_t end = begin + key.size();
    if (identifier || (begin > 0 && (text[begin - 1] == '.' || text[begin - 1] == '\'')) ||
        text.compare(end, 2, " =") == 0) {
      return true;
    }
    from = end;
  }
}

// The --set of a key of the section `prefix` (other than `except`) that `message` names as a
// whole word: the value a check of another key was made against.
const std::string* named_override(const std::map<std::string, std::string>* overrides,
                                  const std::string& prefix, const std::string& except,
                                  const std::string& message) {
  if (overrides == nullptr) return nullptr;
  for (const auto& [set, text] : *overrides) {
    if (set.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string other = set.substr(prefix.size(), set.find('[') - prefix.size());
    if (other != except && other.find('.') == std::string::npos && refers_to(message, other)) {
      return &text;
    }
  }
  return nullptr;
}

}  // namespace

std::string Section::describe(const std::string& key) const {
  const toml::node& n = node(key);
  if (given_ != nullptr) {
    const auto it = given_->find(dotted(key));
    if (it != given_->end()) return it->second;
  }
  return describe_value(n);
}

std::optional<std::string> Section::key_named_in(const std::string& text) const {
  std::optional<std::string> earliest;
  std::size_t first = std::string::npos;
  for (const std::string& key : keys()) {
    const std::size_t at = word_position(text, key);
    if (at < first) {
      first = at;
      earliest = key;
    }
  }
  return earliest;
}

bool Section::overridden(const std::string& key) const {
  return override_of(overrides_, dotted(key)) != nullptr;
}

Location Section::location(const std::string& key) const {
  if (const std::string* set = override_of(overrides_, dotted(key))) return Location{*set, 0, 0};
  if (has(key)) return location_of(node(key), source_);
  if (table_ != nullptr) return location_of(*table_, source_);
  return Location{source_, 0, 0};
}

ConfigError Section::error(const std::string& key, const std::string& message) const {
  Location loc = location(key);
  // A check of this key against another that a --set changed names that --set (a key with no
  // line of its own, as in the embedded default, too).
  if (!overridden(key)) {
    const std::string prefix = name_.empty() ? "" : name_ + ".";
    if (const std::string* set = named_override(overrides_, prefix, key, message)) {
      loc = Location{*set, 0, 0};
    }
  }
  return ConfigError(loc.str() + ": " + dotted(key) + ": " + message);
}

ConfigError Section::error(const std::string& message) const {
  Location loc = table_ ? location_of(*table_, source_) : Location{source_, 0, 0};
  // A check against a key a --set changed names that --set.
  if (const std::string* set =
          named_override(overrides_, name_.empty() ? "" : name_ + ".", "", message)) {
    return ConfigError(*set + ": [" + name_ + "]: " + message);
  }
  // A table that only --set made has no line of its own: name the --set that made it.
  if (loc.line <= 0 && overrides_ != nullptr && !name_.empty()) {
    const std::string prefix = name_ + ".";
    const auto it = overrides_->lower_bound(prefix);
    if (const std::string* whole = override_of(overrides_, name_)) {
      loc = Location{*whole, 0, 0};
    } else if (it != overrides_->end() && it->first.compare(0, prefix.size(), prefix) == 0) {
      loc = Location{it->second, 0, 0};
    }
  }
  return ConfigError(loc.str() + ": [" + name_ + "]: " + message);
}

}  // namespace smc::compose
