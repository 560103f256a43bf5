// What a configuration value is, in the words of a message (describe_value), and the
// classification of a `--set` value that TOML could not read (read_override_value).

#include <smc/compose/value_text.h>

#include <smc/base/format.h>
#include <cerrno>
#include <cstdlib>

namespace smc::compose {

namespace {

// Text TOML would read as a number if it were well formed: an optional sign, digits (with
// '_'), an optional fraction and exponent, and at least one digit.
bool looks_numeric(const std::string& text) {
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  bool digit = false;
  const auto digits = [&] {
    while (i < text.size() &&
           (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '_')) {
      digit = digit || text[i] != '_';
      ++i;
    }
  };
  digits();
  if (i < text.size() && text[i] == '.') {
    ++i;
    digits();
  }
  if (digit && i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    const bool before = digit;
    digit = false;
    digits();
    digit = digit && before;
  }
  return digit && i == text.size();
}

std::string trimmed(const std::string& text) {
  const std::size_t begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return {};
  return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

}  // namespace

std::string describe_value(const toml::node& node) {
  if (const auto* s = node.as_string()) {
    const std::string& text = s->get();
    if (text.empty()) return "an empty string";
    if (looks_numeric(trimmed(text))) {
      return "the quoted string \"" + text +
             "\" (a number is written without quotes: " + trimmed(text) + ")";
    }
    return "the string \"" + text + "\"";
  }
  if (const auto* i = node.as_integer()) return "the number " + std::to_string(i->get());
  if (const auto* f = node.as_floating_point()) return "the number " + format_number(f->get());
  if (const auto* b = node.as_boolean())
    return std::string("the boolean ") + (b->get() ? "true" : "false");
  if (const auto* a = node.as_array()) {
    if (a->empty()) return "an empty list";
    if (a->is_homogeneous(toml::node_type::array)) {
      const std::size_t cols = a->front().as_array()->size();
      bool regular = cols > 0;
      for (const toml::node& row : *a) regular = regular && row.as_array()->size() == cols;
      return regular ? "a " + std::to_string(a->size()) + "x" + std::to_string(cols) + " matrix"
                     : "a list of " + plural(static_cast<long long>(a->size()), "row");
    }
    if (a->is_homogeneous(toml::node_type::string)) {
      return "a list of " + plural(static_cast<long long>(a->size()), "string");
    }
    bool numbers = true;
    for (const toml::node& item : *a) numbers = numbers && item.is_number();
    return "a list of " + plural(static_cast<long long>(a->size()), numbers ? "number" : "entry");
  }
  if (node.is_table()) return "a table";
  return "a date or time";
}

OverrideValue read_override_value(const std::string& text, const std::string& source) {
  OverrideValue out;
  try {
    out.holder = toml::parse("v = " + text, source);
    return out;
  } catch (const toml::parse_error& e) {
    // Not TOML: a bare word such as `--set plant.plugin=linear` is a string.
    out.holder = toml::table{{"v", text}};
    const std::string value = trimmed(text);
    const std::string quoted = "'" + value + "'";
    const std::string toml_says = std::string(e.description());
    if (value.empty()) {
      out.given = "nothing (there is no value after '=')";
    } else if (looks_numeric(value)) {
      std::string digits = value;
      std::erase(digits, '_');
      errno = 0;
      const double v = std::strtod(digits.c_str(), nullptr);
      out.given = errno == ERANGE && v != 0.0
                      ? quoted +
                            ", a number that overflows a double (its magnitude is above "
                            "1.8e308); give a finite number"
                      : quoted + ", a number TOML cannot read (" + toml_says + ")";
    } else if (value.front() == '[') {
      out.given = quoted + ", a list that is not valid TOML (" + toml_says + ")";
    } else if (value.front() == '{') {
      out.given = quoted + ", a table that is not valid TOML (" + toml_says + ")";
    } else if (value.front() == '"' || value.front() == '\'') {
      out.given = quoted + ", a quoted string that is not valid TOML (" + toml_says + ")";
    } else {
      out.given = "the word " + quoted + " (unquoted text that is not a number, read as a string)";
    }
  }
  return out;
}

}  // namespace smc::compose
