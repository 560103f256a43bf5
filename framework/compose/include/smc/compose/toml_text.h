#pragma once
/// @file toml_text.h
/// TOML text of single values and keys, and exact comparison of parsed values: what
/// toml_edit.h writes into a document and checks it against, and what `smc compare` writes
/// for the `--set` of each row.

#include <toml++/toml.h>
#include <string>
#include <string_view>

namespace smc::compose {

/// `value` as TOML on one line, which a document or `--set key=<it>` reads back as the same
/// value: a float in the shortest text that reads back to the same bits
/// (always with a '.' or exponent, so it stays a float: "5.0", "0.1", "1e+300", "inf", "nan"),
/// an integer in decimal, a basic "string" with escapes, an array as "[a, b]", a table as an
/// inline "{ k = v }", a date or time as toml++ writes it.
std::string toml_value_text(const toml::node& value);

/// `key` as TOML: bare when it is made of A-Za-z0-9_- (and not empty), else a quoted string.
std::string toml_key_text(std::string_view key);

/// True when `a` and `b` have the same type and value throughout: tables with the same keys,
/// arrays of the same length, floats bit for bit equal or both NaN; the integer 1 and the float
/// 1.0 differ. Source positions and formatting flags are not compared.
bool same_toml(const toml::node& a, const toml::node& b);

/// The dotted key ("reaching.rho", "surface.Q[1][0]") of the first place where `a` and `b`
/// differ, under `prefix`; empty when same_toml(a, b).
std::string first_toml_difference(const toml::node& a, const toml::node& b,
                                  const std::string& prefix = "");

}  // namespace smc::compose
