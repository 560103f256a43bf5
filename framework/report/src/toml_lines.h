#pragma once
// The lines of a TOML text and the byte offsets of toml++'s source positions (private to
// toml_edit.cc).

#include <toml++/toml.h>
#include <string>
#include <string_view>
#include <vector>

#include <smc/report/toml_edit_error.h>

namespace smc::report {

// The document's lines (1-based) and the byte offsets of toml++'s positions.
class TomlLines {
 public:
  explicit TomlLines(std::string_view text) : text_(text) {
    starts_.push_back(text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0);  // A BOM is no column.
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') starts_.push_back(i + 1);
    }
    const std::size_t nl = text.find('\n');
    eol_ = nl != std::string_view::npos && nl > 0 && text[nl - 1] == '\r' ? "\r\n" : "\n";
  }
  std::string_view text() const { return text_; }
  const std::string& eol() const { return eol_; }
  std::size_t count() const { return starts_.size(); }
  // Line count() + 1 starts at the end of the text.
  std::size_t start(std::size_t line) const {
    return line >= 1 && line <= starts_.size() ? starts_[line - 1] : text_.size();
  }
  // Before the line's "\n" or "\r\n".
  std::size_t end(std::size_t line) const {
    std::size_t e = line < starts_.size() ? starts_[line] - 1 : text_.size();
    if (e > start(line) && text_[e - 1] == '\r') --e;
    return e;
  }
  std::size_t offset(const toml::source_position& p) const {
    if (p.line == 0 || p.line > count()) throw TomlEditError("a value has no source position");
    std::size_t at = start(p.line);
    const std::size_t stop = end(p.line) + (p.line < count() ? 1 : 0);
    for (std::size_t column = 1; column < p.column && at < stop; ++column) {
      ++at;
      while (at < stop && (static_cast<unsigned char>(text_[at]) & 0xC0) == 0x80) ++at;
    }
    return at;
  }

 private:
  std::string_view text_;
  std::vector<std::size_t> starts_;
  std::string eol_;
};

}  // namespace smc::report
