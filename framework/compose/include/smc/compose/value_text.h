#pragma once
/// @file value_text.h
/// What a configuration value is, in the words of a message: what the user gave, so that
/// "must be a number" can end with "got the word 'abc'" rather than the type it became.

#include <toml++/toml.h>
#include <string>

namespace smc::compose {

/// A TOML value as a message shows what was given: "the number 5", "the string \"abc\"", "the
/// quoted string \"1.0\" (a number is written without quotes: 1.0)", "an empty string",
/// "the boolean true", "a list of 2 numbers", "a list of 2 rows", "an empty list", "a table".
std::string describe_value(const toml::node& node);

/// The value of one `--set KEY=VALUE`, read.
struct OverrideValue {
  /// Holds the value under the key "v".
  toml::table holder;
  /// What was given, when the value alone would mislead a message (it became a string):
  /// "nothing (no value after '=')", "the word 'abc' (...)", "'1e400', a number that
  /// overflows a double (...)", "'[1, 2', a list that is not valid TOML (...)". Empty when
  /// describe_value() of the value says it right.
  std::string given;
  const toml::node& node() const { return *holder.get("v"); }
};

/// Reads `text`, the part of a `--set` after '=', as TOML (numbers, arrays, booleans, quoted
/// strings); anything that is not valid TOML becomes a bare string, classified in `given`.
/// Never throws on the value: the key that reads it decides whether a string will do.
OverrideValue read_override_value(const std::string& text, const std::string& source);

}  // namespace smc::compose
