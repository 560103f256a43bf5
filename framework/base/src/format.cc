#include <smc/base/format.h>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

namespace smc {

void append_number(std::string& out, double value, int precision) {
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%.*g", precision, value == 0.0 ? 0.0 : value);
  out.append(buf, static_cast<std::size_t>(n));
}

void append_round_trip(std::string& out, double value) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, value == 0.0 ? 0.0 : value);
  out.append(buf, r.ptr);
}

std::string format_number(double value, int precision) {
  std::string out;
  append_number(out, value, precision);
  return out;
}

std::string plural(long long n, const std::string& noun) {
  if (n == 1) return "1 " + noun;
  // entry → entries (a consonant before the y); key → keys.
  if (noun.size() >= 2 && noun.back() == 'y' &&
      std::string_view("aeiou").find(noun[noun.size() - 2]) == std::string_view::npos) {
    return std::to_string(n) + " " + noun.substr(0, noun.size() - 1) + "ies";
  }
  return std::to_string(n) + " " + noun + "s";
}

std::string format_complex(std::complex<double> value, int precision) {
  if (value.imag() == 0.0) return format_number(value.real(), precision);
  return format_number(value.real(), precision) + (value.imag() > 0 ? " + " : " - ") +
         format_number(std::abs(value.imag()), precision) + "j";
}

std::string format_complex_list(const Eigen::VectorXcd& values, int precision) {
  std::string out;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (i != 0) out += ", ";
    out += format_complex(values(i), precision);
  }
  return out;
}

std::string format_complex_list(const std::vector<std::complex<double>>& values, int precision) {
  return format_complex_list(
      Eigen::Map<const Eigen::VectorXcd>(values.data(), static_cast<Eigen::Index>(values.size())),
      precision);
}

}  // namespace smc
