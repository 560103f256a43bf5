#pragma once
/// @file format.h
/// Compact text for numbers and eigenvalues in messages and reports.

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

namespace smc {

/// "%.6g" (precision digits), with −0 printed as 0. The one number formatter of smc: messages,
/// reports, tables and CSV files all print through it.
std::string format_number(double value, int precision = 6);

/// Appends format_number(value, precision) to `out` without a temporary string (for CSV rows).
void append_number(std::string& out, double value, int precision = 6);

/// Appends the shortest text that reads back to exactly `value` ("0.05", not
/// "0.050000000000000003"), −0 as 0: for CSV files.
void append_round_trip(std::string& out, double value);

/// "1 input", "2 inputs", "2 entries": a count with its noun, singular or plural (the noun
/// takes an "s", or "ies" for its "y" after a consonant).
std::string plural(long long n, const std::string& noun);

/// "-1.5", "-2 + 3j".
std::string format_complex(std::complex<double> value, int precision = 6);

/// "-1, -2 + 3j, -2 - 3j".
std::string format_complex_list(const Eigen::VectorXcd& values, int precision = 6);

/// The same for a std::vector.
std::string format_complex_list(const std::vector<std::complex<double>>& values, int precision = 6);

}  // namespace smc
