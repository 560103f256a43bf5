#pragma once
/// @file toml_edit.h
/// A TOML document's own text, edited so that it reads as another table: what `smc tune`
/// writes as tuned.toml, so that `diff start.toml tuned.toml` shows only what changed.

#include <toml++/toml.h>
#include <functional>
#include <string>
#include <string_view>

#include <smc/report/toml_edit_error.h>

namespace smc::report {

/// The comment for a change, by its dotted key as Config::set() spells it ("reaching.rho",
/// "surface.Q[1][0]", "simulation.noise" for a whole table); empty for none.
using TomlNote = std::function<std::string(const std::string& key)>;

/// `text` edited to parse to exactly `target` (same_toml()), every byte that need not change
/// kept: comments, order, indentation, blank lines, CRLF line endings, a byte-order mark.
/// - A value that differs is replaced where it stands (`key = value`, a dotted key, a key of
///   an inline table), its line keeping its indentation and trailing comment; an array of the
///   same length is edited element by element (a matrix over several lines keeps its layout),
///   one of another length is replaced whole, wherever it spreads over lines.
/// - A key absent from `text` is written after the last key of its table's section (a dotted
///   key when it is in a sub-table, `k = v` inside an inline table); a table absent from
///   `text`, or one that `text` creates only implicitly by a [sub.header], is appended at the
///   end as a [header] with its keys.
/// - A key absent from `target` is commented out (`# key = value`), as is a [table] whose
///   section holds all of it.
/// Every line changed ends with `# <note>` (several notes on a line are joined by "; "): for a
/// replaced value "<note>, was <old text>", for an added key "<note>; not in the file before".
/// @throws TomlEditError naming the key and the reason when `text` is not TOML, when the
///         change is none of the above (a table replaced by a value, a key removed from
///         inside an inline table or an array of tables, an [[array]] of another length), or
///         when the edited text would not read back as `target`.
std::string edit_toml(std::string_view text, const toml::table& target, const TomlNote& note);

}  // namespace smc::report
