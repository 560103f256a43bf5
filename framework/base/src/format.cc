#include <smc/base/format.h>
#include <charconv>
#include <cmath>
#include <cstdio>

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
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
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
