// The editor of toml_edit.h: the differences between the text's table and the target, found
// by walking both, become byte edits of the text at toml++'s source positions (their columns
// count code points; end positions are one past the value, arrays and inline tables included).

#include <smc/report/toml_edit.h>

#include <algorithm>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include <smc/compose/toml_text.h>

#include "toml_lines.h"

namespace smc::report {

using namespace smc::compose;

namespace {

bool is_table_array(const toml::node& node) {
  const toml::array* a = node.as_array();
  if (a == nullptr || a->empty()) return false;
  for (const toml::node& e : *a) {
    if (!e.is_table() || e.as_table()->is_inline()) return false;
  }
  return true;
}

std::string join_key(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

// Where the new keys of a table go: after the last statement of a [header]'s section (line 0:
// the top level's), inside an inline table, or into a [header] appended at the end; `prefix`
// is the table's dotted key from there ("" or "sub.").
struct Anchor {
  enum class Kind { kSection, kInline, kAppend, kNone } kind = Kind::kSection;
  std::size_t header_line = 0;
  const toml::table* inline_table = nullptr;
  std::string header;
  std::string prefix;
};

class Editor {
 public:
  Editor(std::string_view text, const toml::table& original, const TomlNote& note)
      : lines_(text), note_(note) {
    layout(original, true);
    std::sort(headers_.begin(), headers_.end());
    headers_.erase(std::unique(headers_.begin(), headers_.end()), headers_.end());
  }

  // The lines of the [headers] and the lines each statement's value spans.
  void layout(const toml::node& node, bool root = false) {
    if (const toml::table* t = node.as_table(); t != nullptr && !t->is_inline()) {
      if (!root && header_at(*t)) headers_.push_back(t->source().begin.line);
      for (const auto& [k, v] : *t) layout(v);
    } else if (is_table_array(node)) {
      for (const toml::node& e : *node.as_array()) layout(e);
    } else {
      values_.emplace_back(node.source().begin.line, node.source().end.line);
    }
  }

  void tables(const toml::table& o, const toml::table& t, const std::string& path,
              const std::optional<std::string>& header, const Anchor& anchor) {
    for (const auto& [k, v] : o) {
      if (!t.contains(k.str())) remove(v, join_key(path, k.str()));
    }
    for (const auto& [k, v] : t) {
      const std::string key = join_key(path, k.str());
      const toml::node* ov = o.get(k.str());
      std::optional<std::string> sub;
      if (header) sub = (header->empty() ? "" : *header + ".") + toml_key_text(k.str());
      if (ov == nullptr) {
        insert(anchor, k.str(), v, key);
      } else {
        node(*ov, v, key, sub, anchor, k.str());
      }
    }
  }

  std::string apply() const;

 private:
  struct Edit {
    std::size_t begin, end;
    std::string text;
  };

  std::string_view text() const { return lines_.text(); }

  // A [header] of its own (its position is a '[' that starts its line, and no child shares it,
  // as a child does of a table that only a [sub.header] creates).
  bool header_at(const toml::table& t) const {
    const toml::source_region& s = t.source();
    if (s.begin.line == 0) return false;
    const std::size_t at = lines_.offset(s.begin);
    if (at >= text().size() || text()[at] != '[') return false;
    for (std::size_t i = lines_.start(s.begin.line); i < at; ++i) {
      if (text()[i] != ' ' && text()[i] != '\t') return false;
    }
    return true;
  }

  bool implicit(const toml::table& t) const {
    for (const auto& [k, v] : t) {
      if (v.source().begin == t.source().begin) return true;
    }
    return false;
  }

  Anchor anchor_of(const toml::table& t, const Anchor& parent, std::string_view key,
                   const std::optional<std::string>& header) const {
    Anchor a;
    if (t.is_inline()) {
      a.kind = Anchor::Kind::kInline;
      a.inline_table = &t;
    } else if (header_at(t) && !implicit(t)) {
      a.header_line = t.source().begin.line;
    } else if (header_at(t)) {
      a.kind = header ? Anchor::Kind::kAppend : Anchor::Kind::kNone;
      a.header = header.value_or("");
    } else {  // A table of dotted keys: its keys go where its parent's do.
      a = parent;
      a.prefix += toml_key_text(key) + ".";
    }
    return a;
  }

  void node(const toml::node& o, const toml::node& t, const std::string& key,
            const std::optional<std::string>& header, const Anchor& parent, std::string_view name) {
    if (same_toml(o, t)) return;
    if (o.is_table() && t.is_table()) {
      tables(*o.as_table(), *t.as_table(), key, header,
             anchor_of(*o.as_table(), parent, name, header));
      return;
    }
    if (o.is_table() && !o.as_table()->is_inline()) {
      throw TomlEditError(key + " is a table in the file and " + toml_value_text(t) +
                          " in the configuration");
    }
    const toml::array* oa = o.as_array();
    const toml::array* ta = t.as_array();
    if (is_table_array(o)) {
      const bool all_tables =
          ta != nullptr && ta->size() == oa->size() &&
          std::all_of(ta->begin(), ta->end(), [](auto& e) { return e.is_table(); });
      if (!all_tables) {
        throw TomlEditError(key + " is an array of " + std::to_string(oa->size()) +
                            " [[tables]] in the file and something else in the configuration");
      }
      for (std::size_t i = 0; i < oa->size(); ++i) {
        const toml::table& e = *oa->get(i)->as_table();
        node(e, *ta->get(i), key + "[" + std::to_string(i) + "]", std::nullopt, parent, name);
      }
      return;
    }
    if (oa != nullptr && ta != nullptr && oa->size() == ta->size()) {
      for (std::size_t i = 0; i < oa->size(); ++i) {
        node(*oa->get(i), *ta->get(i), key + "[" + std::to_string(i) + "]", std::nullopt, parent,
             name);
      }
      return;
    }
    replace(o, t, key);
  }

  std::string note(const std::string& key, const std::string& fallback) const {
    std::string n = note_ ? note_(key) : std::string();
    return n.empty() ? fallback : n;
  }

  void replace(const toml::node& o, const toml::node& t, const std::string& key) {
    const std::size_t b = lines_.offset(o.source().begin), e = lines_.offset(o.source().end);
    if (!(b < e && e <= text().size())) {
      throw TomlEditError(key + ": toml++ gave no usable source region for its value");
    }
    edits_.push_back({b, e, toml_value_text(t)});
    notes_[o.source().end.line].push_back(note(key, "changed") + ", was " +
                                          collapsed(text().substr(b, e - b)));
  }

  void remove(const toml::node& o, const std::string& key);
  void insert(const Anchor& anchor, std::string_view name, const toml::node& value,
              const std::string& key);
  void insert_inline(const Anchor& anchor, std::string_view name, const toml::node& value,
                     const std::string& key);
  void flatten(const toml::node& value, const std::string& dotted, const std::string& path,
               std::vector<std::string>& statements) const;
  std::pair<std::size_t, std::string> section_end(std::size_t header_line) const;
  static std::string collapsed(std::string_view old);

  TomlLines lines_;
  const TomlNote& note_;
  std::vector<std::size_t> headers_;
  std::vector<std::pair<std::size_t, std::size_t>> values_;
  std::vector<Edit> edits_;
  std::map<std::size_t, std::vector<std::string>> notes_;
  std::vector<std::pair<std::string, std::vector<std::string>>> appended_;
};

std::string Editor::collapsed(std::string_view old) {
  std::string out;
  for (const char c : old) {
    const bool space = c == ' ' || c == '\t' || c == '\r' || c == '\n';
    if (space && (out.empty() || out.back() == ' ')) continue;
    out += space ? ' ' : c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  constexpr std::size_t kMax = 80;
  if (out.size() > kMax) {
    std::size_t cut = kMax;
    while (cut > 0 && (static_cast<unsigned char>(out[cut]) & 0xC0) == 0x80) --cut;
    out = out.substr(0, cut) + "...";
  }
  return out;
}

// The last line of the section of the [header] at `header_line` (0: the top level) that holds
// a statement, or the header's own line; and the indentation of that statement's first line.
std::pair<std::size_t, std::string> Editor::section_end(std::size_t header_line) const {
  const auto next = std::upper_bound(headers_.begin(), headers_.end(), header_line);
  const std::size_t stop = next == headers_.end() ? lines_.count() + 1 : *next;
  std::size_t last = header_line, first = 0;
  for (const auto& [begin, end] : values_) {
    if (begin > header_line && begin < stop && end >= last) {
      last = end;
      first = begin;
    }
  }
  // No key at the top level: after the file's opening comments, not above them.
  for (bool opening = header_line == 0 && last == 0;
       opening && last + 1 <= lines_.count() && last + 1 < stop;) {
    const std::string_view line =
        text().substr(lines_.start(last + 1), lines_.end(last + 1) - lines_.start(last + 1));
    const std::size_t c = line.find_first_not_of(" \t");
    opening = c != std::string_view::npos && line[c] == '#';
    if (opening) ++last;
  }
  std::string indent;
  if (first > 0) {
    const std::string_view line =
        text().substr(lines_.start(first), lines_.end(first) - lines_.start(first));
    indent = std::string(line.substr(0, line.find_first_not_of(" \t")));
  }
  return {last, indent};
}

void Editor::remove(const toml::node& o, const std::string& key) {
  const toml::source_region& s = o.source();
  std::size_t first = s.begin.line, last = s.end.line;
  if (const toml::table* t = o.as_table(); t != nullptr && !t->is_inline()) {
    // A [table] whose section holds all of it.
    if (!header_at(*t) || implicit(*t)) {
      throw TomlEditError(key + " is removed, but the file writes it under other [headers]");
    }
    last = section_end(first).first;
    const auto next = std::upper_bound(headers_.begin(), headers_.end(), first);
    bool inside = true;
    std::vector<const toml::node*> stack{t};
    while (!stack.empty()) {
      const toml::node* n = stack.back();
      stack.pop_back();
      inside = inside && (next == headers_.end() || n->source().begin.line < *next);
      if (const toml::table* c = n->as_table()) {
        for (const auto& [k, v] : *c) stack.push_back(&v);
      }
    }
    if (!inside) {
      throw TomlEditError(key + " is removed, but the file writes part of it under [sub.headers]");
    }
  } else if (is_table_array(o)) {
    throw TomlEditError(key + " is removed, but the file writes it as [[" + key + "]] tables");
  } else {
    // A `key = value` statement on lines of its own.
    const std::string_view before =
        text().substr(lines_.start(first), lines_.offset(s.begin) - lines_.start(first));
    const std::string_view after =
        text().substr(lines_.offset(s.end), lines_.end(last) - lines_.offset(s.end));
    const std::size_t eq = before.find_last_not_of(" \t");
    const std::size_t rest = after.find_first_not_of(" \t");
    const bool own_line = eq != std::string_view::npos && before[eq] == '=' &&
                          before.find_first_of("{,") == std::string_view::npos &&
                          (rest == std::string_view::npos || after[rest] == '#');
    if (!own_line) {
      throw TomlEditError(key + " is removed, but the file writes it inside another value");
    }
  }
  for (std::size_t line = first; line <= last; ++line) {
    edits_.push_back({lines_.start(line), lines_.start(line), "# "});
  }
  notes_[last].push_back(note(key, "removed"));
}

constexpr const char* kNewKeySuffix = "; not in the file before";

// A new key of an inline table: one more `key = value` before its closing brace.
void Editor::insert_inline(const Anchor& anchor, std::string_view name, const toml::node& value,
                           const std::string& key) {
  const toml::table& t = *anchor.inline_table;
  const std::size_t close = lines_.offset(t.source().end) - 1;
  if (close >= text().size() || text()[close] != '}') {
    throw TomlEditError(key + ": toml++ gave no usable source region for its inline table");
  }
  const std::size_t last = text().substr(0, close).find_last_not_of(" \t");
  const bool empty = text()[last] == '{';
  const std::string statement =
      anchor.prefix + toml_key_text(name) + " = " + toml_value_text(value);
  edits_.push_back({last + 1, last + 1,
                    (empty ? " " : ", ") + statement + (empty && close == last + 1 ? " " : "")});
  notes_[t.source().end.line].push_back(note(key, "added") + kNewKeySuffix);
}

// Statements, one a line: a table's keys as dotted keys.
void Editor::flatten(const toml::node& value, const std::string& dotted, const std::string& path,
                     std::vector<std::string>& statements) const {
  const toml::table* t = value.as_table();
  if (t != nullptr && !t->empty()) {
    for (const auto& [k, c] : *t) {
      flatten(c, dotted + "." + toml_key_text(k.str()), join_key(path, k.str()), statements);
    }
    return;
  }
  statements.push_back(dotted + " = " + toml_value_text(value) + "  # " + note(path, "added") +
                       kNewKeySuffix + lines_.eol());
}

void Editor::insert(const Anchor& anchor, std::string_view name, const toml::node& value,
                    const std::string& key) {
  if (anchor.kind == Anchor::Kind::kNone) {
    throw TomlEditError(key +
                        " is new, and its table is created only by a [header] inside an "
                        "array of tables");
  }
  if (anchor.kind == Anchor::Kind::kInline) {
    insert_inline(anchor, name, value, key);
    return;
  }
  std::vector<std::string> statements;
  if (anchor.kind == Anchor::Kind::kSection && anchor.header_line == 0 && anchor.prefix.empty() &&
      value.is_table()) {
    // A new top-level table: a [header] at the end.
    appended_.emplace_back(toml_key_text(name), std::vector<std::string>{});
    for (const auto& [k, c] : *value.as_table()) {
      flatten(c, toml_key_text(k.str()), join_key(key, k.str()), statements);
    }
    appended_.back().second = std::move(statements);
    return;
  }
  flatten(value, anchor.prefix + toml_key_text(name), key, statements);
  if (anchor.kind == Anchor::Kind::kAppend) {
    auto block = std::find_if(appended_.begin(), appended_.end(),
                              [&](const auto& b) { return b.first == anchor.header; });
    if (block == appended_.end()) {
      appended_.emplace_back(anchor.header, std::vector<std::string>{});
      block = appended_.end() - 1;
    }
    block->second.insert(block->second.end(), statements.begin(), statements.end());
    return;
  }
  const auto [last, indent] = section_end(anchor.header_line);
  const std::size_t at = lines_.start(last + 1);
  std::string text_in = at == text().size() && !text().empty() && text().back() != '\n'
                            ? lines_.eol()
                            : std::string();
  for (const std::string& s : statements) text_in += indent + s;
  edits_.push_back({at, at, text_in});
}

std::string Editor::apply() const {
  std::vector<Edit> all = edits_;
  for (const auto& [line, notes] : notes_) {
    std::string comment = "  #";
    for (std::size_t i = 0; i < notes.size(); ++i) comment += (i ? "; " : " ") + notes[i];
    all.push_back({lines_.end(line), lines_.end(line), comment});
  }
  // Stable: edits at one place keep the order they were made in.
  std::stable_sort(all.begin(), all.end(),
                   [](const Edit& a, const Edit& b) { return a.begin < b.begin; });
  std::string out;
  std::size_t at = 0;
  for (const Edit& e : all) {
    if (e.begin < at) throw TomlEditError("two changes overlap in the text");
    out.append(text().substr(at, e.begin - at));
    out += e.text;
    at = e.end;
  }
  out.append(text().substr(at));
  // New [tables] at the end, after a blank line.
  for (const auto& [header, statements] : appended_) {
    if (!out.empty() && out.back() != '\n') out += lines_.eol();
    out += lines_.eol() + "[" + header + "]" + lines_.eol();
    for (const std::string& s : statements) out += s;
  }
  return out;
}

}  // namespace

std::string edit_toml(std::string_view text, const toml::table& target, const TomlNote& note) {
  toml::table original;
  try {
    original = toml::parse(text);
  } catch (const toml::parse_error& e) {
    throw TomlEditError(std::string("the text is not TOML: ") + std::string(e.description()));
  }
  Editor editor(text, original, note);
  editor.tables(original, target, "", std::string(), Anchor{});
  std::string out = editor.apply();
  toml::table again;
  try {
    again = toml::parse(out);
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << e.source().begin.line;
    throw TomlEditError("the edited text would not be TOML (line " + where.str() + ": " +
                        std::string(e.description()) + ")");
  }
  const std::string difference = first_toml_difference(again, target);
  if (!difference.empty()) {
    throw TomlEditError("the edited text would read back differently at " + difference);
  }
  return out;
}

}  // namespace smc::report
