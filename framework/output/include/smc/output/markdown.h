#pragma once
// Text for the Markdown reports. Internal to compose.

#include <string>

namespace smc::output::detail {

/// `text` as one Markdown table cell or heading: '|' escaped (it would split a cell), a line
/// break ('\n' or '\r') made a space (it would end the row or the heading).
inline std::string markdown_cell(std::string text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '|')
      text.replace(i++, 1, "\\|");
    else if (text[i] == '\n' || text[i] == '\r')
      text[i] = ' ';
  }
  return text;
}

}  // namespace smc::output::detail
