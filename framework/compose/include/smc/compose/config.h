#pragma once
/// @file config.h
/// TOML configuration with source locations, `--set` overrides, and a checked section reader.

#include <smc/base/error.h>
#include <smc/core/parameters.h>
#include <toml++/toml.h>
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace smc::compose {

/// Where a value came from: "file:line:column", or "--set key=value".
struct Location {
  std::string source;
  int line = 0;
  int column = 0;
  std::string str() const;
};

/// Location of a parsed node (its own source, so `--set` values point at the override).
Location location_of(const toml::node& node, const std::string& fallback_source);

/// The largest configuration file read (16 MiB): anything larger is refused unread.
inline constexpr std::uintmax_t kMaxConfigBytes = 16u << 20;

/// A parsed configuration document.
class Config {
 public:
  /// Reads a regular file of at most kMaxConfigBytes (a folder, device or pipe is refused
  /// without reading from it) and parses it.
  /// @throws ConfigError with file:line:column on a syntax error, or naming the file when it is
  ///         missing, not a regular file, too large or unreadable.
  static Config from_file(const std::filesystem::path& file);
  /// Keeps `text`: text() returns it.
  /// @throws ConfigError with source:line:column on a syntax error.
  static Config from_string(std::string_view text, const std::string& source_name,
                            const std::filesystem::path& base_dir);

  /// A document built in memory (a Python dict); errors name `source_name` without a line.
  static Config from_table(toml::table table, const std::string& source_name,
                           const std::filesystem::path& base_dir);

  /// A document given as JSON (from Python, or any caller without TOML): objects are tables,
  /// arrays arrays (of tables when they hold objects), numbers, strings and booleans as
  /// themselves. Errors name `source_name` without a line, as from_table() does.
  /// @throws ConfigError naming the dotted key of a value a configuration cannot hold (null,
  ///         an integer beyond 64 bits) or of a top level that is not an object.
  static Config from_json(const nlohmann::json& document, const std::string& source_name,
                          const std::filesystem::path& base_dir);

  /// Applies "dotted.key=value". The value is read as TOML (numbers, arrays, booleans,
  /// quoted strings); anything that is not valid TOML is taken as a bare string, and what it
  /// was (nothing, a word, a number that overflows, a malformed list) is kept for the message
  /// of a key that wanted something else (Section::describe).
  /// @throws ConfigError for a malformed assignment or a path through a non-table.
  void apply_override(const std::string& assignment);

  /// Sets "dotted.key" (or an element, "key[i]", "key[i][j]", of an array already there) to
  /// `value`; `source` names the origin in later errors ("--set ...", "tune.scenarios[1]").
  /// @throws ConfigError for a path through a non-table, or an element that does not exist.
  void set(const std::string& key, const toml::node& value, const std::string& source);

  /// Removes "dotted.key" (`--unset`), so that a changed law or kind can drop the keys of the
  /// old one: `--set reaching.law=super_twisting --unset reaching.lambda`.
  /// @throws ConfigError naming the nearest existing key when there is no such key.
  void remove_key(const std::string& key);

  /// The document as TOML text (`smc config show`).
  std::string toml_text() const;

  /// The text the document was parsed from (from_file(), from_string()), before any set() or
  /// remove_key(); null for from_table() and the embedded default, which are not the user's.
  const std::string* text() const { return text_.get(); }

  const toml::table& root() const { return root_; }
  /// Dotted keys set by apply_override(), with the `--set` text that set them.
  const std::map<std::string, std::string>& overrides() const { return overrides_; }
  /// Dotted keys whose `--set` value was not TOML, with what was given (see apply_override).
  const std::map<std::string, std::string>& given() const { return given_; }
  /// A Section over the whole document (name ""), aware of the overrides.
  class Section top() const;
  const std::string& source() const { return source_; }
  /// Folder that relative paths in the file are resolved against.
  const std::filesystem::path& base_dir() const { return base_dir_; }

 private:
  toml::table root_;
  std::shared_ptr<const std::string> text_;  // Shared: a Config is copied per flight.
  std::map<std::string, std::string> overrides_;
  std::map<std::string, std::string> given_;
  std::string source_;
  std::filesystem::path base_dir_;
};

/// Reader of one table of the configuration, e.g. [reaching]. Every error carries the location
/// of the offending value and the dotted key.
class Section {
 public:
  /// @param table may be null (section absent: every key is missing).
  /// @param overrides dotted keys set on the command line (for error locations), may be null.
  /// @param given what a `--set` gave that was not TOML (Config::given()), may be null.
  Section(const toml::table* table, std::string name, std::string source,
          const std::map<std::string, std::string>* overrides = nullptr,
          const std::map<std::string, std::string>* given = nullptr);

  const std::string& name() const { return name_; }
  bool present() const { return table_ != nullptr; }
  bool has(const std::string& key) const;
  std::vector<std::string> keys() const;

  /// @throws ConfigError for the first key not in `allowed`, with the nearest allowed key.
  void allow_only(const std::vector<std::string>& allowed) const;

  /// The value of a key. @throws ConfigError if it is absent.
  const toml::node& node(const std::string& key) const;
  double number(const std::string& key) const;
  double number_or(const std::string& key, double fallback) const;
  std::string string(const std::string& key) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  /// Array of rows → matrix. @throws ConfigError for ragged rows or non-numbers.
  Eigen::MatrixXd matrix(const std::string& key) const;
  Eigen::VectorXd vector(const std::string& key) const;
  /// A string or an array of strings.
  std::vector<std::string> strings(const std::string& key) const;
  /// A nested table. Returns a Section over it (absent when missing).
  Section table(const std::string& key) const;
  /// Each table of the array of tables `key` (`[[section.key]]` blocks) as a Section named
  /// "section.key[i]"; empty when the key is absent.
  /// @throws ConfigError when the key is not an array of tables.
  std::vector<Section> tables(const std::string& key) const;
  /// A boolean key, or `fallback` when absent. @throws ConfigError for anything but true/false.
  bool flag_or(const std::string& key, bool fallback) const;
  /// The string `key` checked as a folder name of an output (letters, digits, '_', '-', '.',
  /// not starting with '.') and not in `taken`.
  /// @throws ConfigError otherwise, naming the rule or the duplicate.
  std::string folder_name(const std::string& key, const std::vector<std::string>& taken) const;

  /// Refuses a value whose magnitude exceeds `limit` (gains, widths and bounds: their squares
  /// and products in a design must stay finite).
  /// @throws ConfigError at `key`, with the largest entry and the limit.
  void check_magnitude(const std::string& key, const Eigen::MatrixXd& value,
                       double limit = kMaxGain) const;
  void check_magnitude(const std::string& key, double value, double limit = kMaxGain) const;

  /// Where the value of `key` came from: the `--set` that set it (or set an element of it,
  /// key[i]), else its file:line:column, else the section's.
  Location location(const std::string& key) const;
  /// "source:line:col: section.key: message". When `key` itself comes from the file but the
  /// message refers to another key of the section that a `--set` gave ("dt = 0.0007" in a
  /// check of t_final; a plain word counts only as "key =", "section.key" or 'key'), the
  /// location is that `--set`: the value the user just changed.
  ConfigError error(const std::string& key, const std::string& message) const;
  /// "source:line:col: [section]: message", at the section's table (or, for a table that only
  /// `--set` made, at the first `--set` into it).
  ConfigError error(const std::string& message) const;

  /// What the value of `key` is, as a message says what was given: describe_value() of it, or
  /// for a `--set` that was not TOML what it was ("the word 'abc' ...", "nothing ...").
  /// @throws ConfigError if the key is absent.
  std::string describe(const std::string& key) const;

  /// The key of this section that free text (a plant's refusal) names as a whole word, the
  /// earliest named ("k and c must be >= 0" names k); none when it names no key.
  std::optional<std::string> key_named_in(const std::string& text) const;

  /// Whether a `--set` (or keyword argument) gave `key`, or an element of it.
  bool overridden(const std::string& key) const;

  /// "section.key", the name of `key` in messages.
  std::string dotted(const std::string& key) const;

 private:
  const toml::table* table_;
  const std::map<std::string, std::string>* overrides_;
  const std::map<std::string, std::string>* given_;
  std::string name_;
  std::string source_;
};

/// Converts a TOML value to a plant parameter (number, array, array of rows, strings).
/// @throws ConfigError naming `where` for anything else, saying what was given.
ParameterValue to_parameter(const toml::node& node, const std::string& where,
                            const std::string& source);

/// The same for `section.key`, located at the key and saying what a `--set` gave.
/// @throws ConfigError as to_parameter() above.
ParameterValue to_parameter(const Section& section, const std::string& key);

/// A numeric matrix from a TOML array of rows (or a flat array, as a column).
Eigen::MatrixXd to_matrix(const toml::node& node, const std::string& where,
                          const std::string& source);

}  // namespace smc::compose
