#include <smc/compose/config.h>
#include <smc/compose/value_text.h>

#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <fstream>
#include <sstream>

namespace smc::compose {

std::string Location::str() const {
  if (line <= 0) return source;
  return source + ":" + std::to_string(line) + ":" + std::to_string(column);
}

Location location_of(const toml::node& node, const std::string& fallback_source) {
  const toml::source_region& src = node.source();
  Location loc;
  loc.source = src.path ? *src.path : fallback_source;
  loc.line = static_cast<int>(src.begin.line);
  loc.column = static_cast<int>(src.begin.column);
  return loc;
}

namespace {

ConfigError parse_failure(const toml::parse_error& e, const std::string& source) {
  const auto& begin = e.source().begin;
  std::ostringstream msg;
  msg << (e.source().path ? *e.source().path : source) << ":" << begin.line << ":" << begin.column
      << ": TOML syntax error: " << e.description();
  return ConfigError(msg.str());
}

ConfigError error_at(const toml::node& node, const std::string& where, const std::string& source,
                     const std::string& message) {
  return ConfigError(location_of(node, source).str() + ": " + where + ": " + message);
}

}  // namespace

Config Config::from_file(const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  const std::string name = "configuration file '" + file.string() + "'";
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (ec || !fs::exists(status)) {
    throw ConfigError("cannot read " + name +
                      ": no such file (the path is resolved against the working directory)");
  }
  if (!fs::is_regular_file(status)) {
    throw ConfigError(name +
                      " is not a regular file (a folder, device or pipe); give the path "
                      "of a .toml file");
  }
  const std::uintmax_t size = fs::file_size(file, ec);
  if (!ec && size > kMaxConfigBytes) {
    throw ConfigError(name + " is " + std::to_string(size) +
                      " bytes; a configuration may be at "
                      "most " +
                      std::to_string(kMaxConfigBytes) + " bytes (" +
                      std::to_string(kMaxConfigBytes >> 20) + " MiB): is it the right file?");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError("cannot read " + name + ": permission denied or unreadable");
  // Read at most one byte past the limit, whatever the size said (the file may grow).
  std::string text(static_cast<std::size_t>(kMaxConfigBytes) + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxConfigBytes) {
    throw ConfigError(name + " is larger than " + std::to_string(kMaxConfigBytes) + " bytes");
  }
  std::filesystem::path base = file.parent_path();
  if (base.empty()) base = ".";
  return from_string(text, file.string(), base);
}

Config Config::from_string(std::string_view text, const std::string& source_name,
                           const std::filesystem::path& base_dir) {
  Config config;
  config.source_ = source_name;
  config.base_dir_ = base_dir;
  try {
    config.root_ = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw parse_failure(e, source_name);
  }
  config.text_ = std::make_shared<const std::string>(text);
  return config;
}

Config Config::from_table(toml::table table, const std::string& source_name,
                          const std::filesystem::path& base_dir) {
  Config config;
  config.source_ = source_name;
  config.base_dir_ = base_dir;
  config.root_ = std::move(table);
  return config;
}

std::string Config::toml_text() const {
  std::ostringstream out;
  out << root_ << "\n";
  return out.str();
}

Section Config::top() const {
  return Section(&root_, "", source_, &overrides_, &given_);
}

Section::Section(const toml::table* table, std::string name, std::string source,
                 const std::map<std::string, std::string>* overrides,
                 const std::map<std::string, std::string>* given)
    : table_(table),
      overrides_(overrides),
      given_(given),
      name_(std::move(name)),
      source_(std::move(source)) {}

bool Section::has(const std::string& key) const {
  return table_ != nullptr && table_->contains(key);
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> out;
  if (table_ == nullptr) return out;
  for (const auto& [k, v] : *table_) out.emplace_back(k.str());
  return out;
}

std::string Section::dotted(const std::string& key) const {
  return name_.empty() ? key : name_ + "." + key;
}

void Section::allow_only(const std::vector<std::string>& allowed) const {
  if (table_ == nullptr) return;
  for (const auto& [k, v] : *table_) {
    const std::string key(k.str());
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const Location loc = location(key);
    std::string where = name_.empty() ? "top level" : "[" + name_ + "]";
    // A key the file keeps while --set changed what reads it (a law, a kind): say how to drop it.
    std::string hint;
    if (overrides_ != nullptr && !overrides_->contains(dotted(key))) {
      for (const auto& [set, text] : *overrides_) {
        if (set.rfind(name_.empty() ? "" : name_ + ".", 0) == 0) {
          // From Python (smc.simulate(..., reaching__law=...)) a key is dropped by giving None.
          const bool python = text.rfind("keyword argument ", 0) == 0;
          hint = " (" + text + " changed this section; drop the key with " +
                 (python ? "**{\"" + dotted(key) +
                               "\": None}, or give the table whole with smc.replace()"
                         : "--unset " + dotted(key)) +
                 ")";
          break;
        }
      }
    }
    throw UnknownKeyError(loc.str() + ": unknown key '" + key + "' in " + where +
                          did_you_mean(key, allowed) + "; valid keys: " + join(allowed) + hint);
  }
}

const toml::node& Section::node(const std::string& key) const {
  const toml::node* n = table_ ? table_->get(key) : nullptr;
  if (n == nullptr) {
    const std::string where = name_.empty() ? "the top level" : "[" + name_ + "]";
    throw ConfigError(source_ + ": missing key '" + dotted(key) + "': add it to " + where);
  }
  return *n;
}

void Section::check_magnitude(const std::string& key, const Eigen::MatrixXd& value,
                              double limit) const {
  const std::string refusal = magnitude_refusal(value, limit);
  if (!refusal.empty()) throw error(key, refusal);
}

void Section::check_magnitude(const std::string& key, double value, double limit) const {
  check_magnitude(key, Eigen::MatrixXd::Constant(1, 1, value), limit);
}

double Section::number(const std::string& key) const {
  const toml::node& n = node(key);
  const std::optional<double> v = n.value<double>();
  if (!n.is_number() || !v) {
    throw error(key, "must be a number, got " + describe(key));
  }
  if (!std::isfinite(*v)) throw error(key, "must be finite");
  return *v;
}

double Section::number_or(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

std::string Section::string(const std::string& key) const {
  const toml::node& n = node(key);
  if (!n.is_string()) {
    throw error(key, "must be a string, got " + describe(key));
  }
  return std::string(*n.value<std::string_view>());
}

std::string Section::string_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

Eigen::MatrixXd Section::matrix(const std::string& key) const {
  const toml::node& n = node(key);
  if (!n.is_array() || n.as_array()->empty()) {
    throw error(key,
                "must be a non-empty array of numbers or an array of rows, got " + describe(key));
  }
  return to_matrix(n, dotted(key), location(key).source);
}

Eigen::VectorXd Section::vector(const std::string& key) const {
  const Eigen::MatrixXd m = matrix(key);
  if (m.cols() != 1) {
    throw error(key, "must be a flat array of numbers, e.g. [1.0, 2.0], got " + describe(key));
  }
  return m.col(0);
}

std::vector<std::string> Section::strings(const std::string& key) const {
  const toml::node& n = node(key);
  if (n.is_string()) return {std::string(*n.value<std::string_view>())};
  std::vector<std::string> out;
  if (const toml::array* a = n.as_array()) {
    for (const toml::node& item : *a) {
      if (!item.is_string()) break;
      out.emplace_back(*item.value<std::string_view>());
    }
    if (out.size() == a->size() && !out.empty()) return out;
  }
  throw error(key, "must be a string or a non-empty array of strings, got " + describe(key));
}

Section Section::table(const std::string& key) const {
  if (!has(key)) return Section(nullptr, dotted(key), source_, overrides_, given_);
  const toml::node& n = node(key);
  if (!n.is_table()) throw error(key, "must be a table, got " + describe(key));
  return Section(n.as_table(), dotted(key), source_, overrides_, given_);
}

std::vector<Section> Section::tables(const std::string& key) const {
  std::vector<Section> out;
  if (!has(key)) return out;
  const toml::array* list = node(key).as_array();
  const std::string blocks = "write [[" + dotted(key) + "]] blocks";
  if (list == nullptr) throw error(key, "must be a list of tables: " + blocks);
  for (std::size_t i = 0; i < list->size(); ++i) {
    const toml::table* t = list->get(i)->as_table();
    if (t == nullptr) {
      throw error(key, "entry " + std::to_string(i) + " is not a table: " + blocks);
    }
    out.emplace_back(t, dotted(key) + "[" + std::to_string(i) + "]", source_, overrides_, given_);
  }
  return out;
}

bool Section::flag_or(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const toml::node& n = node(key);
  if (!n.is_boolean()) throw error(key, "must be true or false, got " + describe(key));
  return n.as_boolean()->get();
}

std::string Section::folder_name(const std::string& key,
                                 const std::vector<std::string>& taken) const {
  const std::string name = string(key);
  if (name.empty() ||
      name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") !=
          std::string::npos ||
      name.front() == '.') {
    throw error(key, "'" + name + "' cannot name a folder: use letters, digits, '_', '-' and '.'");
  }
  if (std::find(taken.begin(), taken.end(), name) != taken.end()) {
    throw error(key, "'" + name + "' is used twice");
  }
  return name;
}

Eigen::MatrixXd to_matrix(const toml::node& node, const std::string& where,
                          const std::string& source) {
  const toml::array* rows = node.as_array();
  if (rows == nullptr || rows->empty()) {
    throw error_at(
        node, where, source,
        "must be a non-empty array of numbers or an array of rows, got " + describe_value(node));
  }
  const auto number_at = [&](const toml::node& item, const std::string& entry) {
    const std::optional<double> v = item.value<double>();
    if (!item.is_number() || !v) {
      throw error_at(item, where, source,
                     entry + " is " + describe_value(item) + "; entries must be numbers");
    }
    if (!std::isfinite(*v)) throw error_at(item, where, source, "entries must be finite");
    return *v;
  };
  if (!(*rows)[0].is_array()) {
    Eigen::MatrixXd v(static_cast<Eigen::Index>(rows->size()), 1);
    for (std::size_t i = 0; i < rows->size(); ++i) {
      v(static_cast<Eigen::Index>(i), 0) = number_at((*rows)[i], "entry " + std::to_string(i + 1));
    }
    return v;
  }
  const std::size_t cols = (*rows)[0].as_array()->size();
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows->size()), static_cast<Eigen::Index>(cols));
  for (std::size_t i = 0; i < rows->size(); ++i) {
    const toml::array* row = (*rows)[i].as_array();
    if (row == nullptr || row->size() != cols || cols == 0) {
      throw error_at((*rows)[i], where, source,
                     "row " + std::to_string(i + 1) + " must be an array of " +
                         plural(static_cast<long long>(cols), "number") + " like the first row");
    }
    for (std::size_t j = 0; j < cols; ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          number_at((*row)[j], "row " + std::to_string(i + 1) + ", entry " + std::to_string(j + 1));
    }
  }
  return m;
}

ParameterValue to_parameter(const toml::node& node, const std::string& where,
                            const std::string& source) {
  if (node.is_number()) {
    const double v = *node.value<double>();
    if (!std::isfinite(v)) throw error_at(node, where, source, "must be finite");
    return v;
  }
  if (const std::optional<std::string_view> word = node.value<std::string_view>();
      node.is_string() && word) {
    return std::vector<std::string>{std::string(*word)};
  }
  if (const toml::array* a = node.as_array(); a != nullptr && !a->empty()) {
    // Names when every entry is a string, numbers when none is; in a mix, the odd one out (the
    // fewer kind, strings on a tie) is reported where it was given.
    std::size_t strings = 0;
    for (const toml::node& item : *a) strings += item.is_string() ? 1 : 0;
    if (strings == a->size()) {
      std::vector<std::string> out;
      for (const toml::node& item : *a) out.emplace_back(*item.value<std::string_view>());
      return out;
    }
    if (strings > 0) {
      const bool odd_string = 2 * strings <= a->size();
      for (std::size_t i = 0; i < a->size(); ++i) {
        if ((*a)[i].is_string() != odd_string) continue;
        throw error_at((*a)[i], where, source,
                       "entry " + std::to_string(i + 1) + " is " + describe_value((*a)[i]) +
                           " among " + (odd_string ? "numbers" : "strings") +
                           "; a list holds only numbers (or rows) or only strings");
      }
    }
    const Eigen::MatrixXd m = to_matrix(node, where, source);
    if (!(*a)[0].is_array()) return Eigen::VectorXd(m.col(0));
    return m;
  }
  throw error_at(node, where, source,
                 "a parameter must be a number, an array of numbers, an array of rows, a string "
                 "or an array of strings; got " +
                     describe_value(node));
}

ParameterValue to_parameter(const Section& section, const std::string& key) {
  const toml::node& node = section.node(key);
  if (node.is_boolean() || node.is_table() || node.is_date() || node.is_time() ||
      node.is_date_time()) {
    throw section.error(key,
                        "a parameter must be a number, an array of numbers, an array of rows, a "
                        "string or an array of strings; got " +
                            section.describe(key));
  }
  return to_parameter(node, section.dotted(key), section.location(key).source);
}

}  // namespace smc::compose
