#include <smc/compose/toml_text.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace smc::compose {

namespace {

std::string basic_string_text(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          char escape[8];
          std::snprintf(escape, sizeof escape, "\\u%04X", static_cast<unsigned>(c));
          out += escape;
        } else {
          out += c;  // UTF-8 passes through.
        }
    }
  }
  return out + "\"";
}

std::string float_text(double v) {
  if (std::isnan(v)) return std::signbit(v) ? "-nan" : "nan";
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  std::string out(buffer, ec == std::errc() ? end : buffer);
  if (out.find_first_of(".e") == std::string::npos) out += ".0";
  return out;
}

std::string key_path(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

}  // namespace

std::string toml_key_text(std::string_view key) {
  bool bare = !key.empty();
  for (const char c : key) {
    bare = bare && ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-');
  }
  return bare ? std::string(key) : basic_string_text(key);
}

std::string toml_value_text(const toml::node& value) {
  if (const auto* t = value.as_table()) {
    if (t->empty()) return "{}";
    std::string out = "{ ";
    bool first = true;
    for (const auto& [k, v] : *t) {
      if (!first) out += ", ";
      first = false;
      out += toml_key_text(k.str()) + " = " + toml_value_text(v);
    }
    return out + " }";
  }
  if (const auto* a = value.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) {
      if (i > 0) out += ", ";
      out += toml_value_text(*a->get(i));
    }
    return out + "]";
  }
  if (const auto* s = value.as_string()) return basic_string_text(s->get());
  if (const auto* i = value.as_integer()) return std::to_string(i->get());
  if (const auto* f = value.as_floating_point()) return float_text(f->get());
  if (const auto* b = value.as_boolean()) return b->get() ? "true" : "false";
  std::ostringstream out;  // A date, a time or a date-time.
  value.visit([&](const auto& node) { out << node; });
  return out.str();
}

std::string first_toml_difference(const toml::node& a, const toml::node& b,
                                  const std::string& prefix) {
  const std::string here = prefix.empty() ? "(the whole document)" : prefix;
  if (a.type() != b.type()) return here;
  if (const auto* ta = a.as_table()) {
    const toml::table& tb = *b.as_table();
    for (const auto& [k, v] : *ta) {
      const toml::node* w = tb.get(k.str());
      if (w == nullptr) return key_path(prefix, k.str());
      std::string d = first_toml_difference(v, *w, key_path(prefix, k.str()));
      if (!d.empty()) return d;
    }
    for (const auto& [k, v] : tb) {
      if (!ta->contains(k.str())) return key_path(prefix, k.str());
    }
    return "";
  }
  if (const auto* aa = a.as_array()) {
    const toml::array& ab = *b.as_array();
    if (aa->size() != ab.size()) return here;
    for (std::size_t i = 0; i < aa->size(); ++i) {
      std::string d =
          first_toml_difference(*aa->get(i), *ab.get(i), prefix + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  if (const auto* fa = a.as_floating_point()) {
    const double x = fa->get(), y = b.as_floating_point()->get();
    const bool same =
        (std::isnan(x) && std::isnan(y)) || (x == y && std::signbit(x) == std::signbit(y));
    return same ? "" : here;
  }
  bool same = false;
  a.visit([&](const auto& node) {
    using Node = std::remove_cvref_t<decltype(node)>;
    if constexpr (toml::is_value<Node>) {
      same = node.get() == b.as<typename Node::value_type>()->get();
    }
  });
  return same ? "" : here;
}

bool same_toml(const toml::node& a, const toml::node& b) {
  return first_toml_difference(a, b).empty();
}

}  // namespace smc::compose
