#pragma once
// Where a value stands in a TOML text, found in the text itself: the "source:line:column" a
// configuration error should name, computed independently of the reader.

#include <sstream>
#include <string>

namespace smc::test {

/// "source:L:C" of `value` on the first line of `text` that contains `line_text` (L and C
/// from 1); "(not in the text)" when there is no such line.
inline std::string toml_at(const std::string& text, const std::string& line_text,
                           const std::string& value, const std::string& source = "<test>") {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find(line_text) == std::string::npos) continue;
    const std::size_t column = line.find(value, line.find(line_text));
    if (column == std::string::npos) break;
    return source + ":" + std::to_string(n) + ":" + std::to_string(column + 1);
  }
  return "(not in the text)";
}

}  // namespace smc::test
