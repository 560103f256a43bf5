#pragma once
/// @file format.h
/// Compact text for numbers and eigenvalues in messages and reports.

#include <Eigen/Core>
#include <complex>
#include <string>

namespace smc {

/// "%.6g" (precision digits), with −0 printed as 0.
std::string format_number(double value, int precision = 6);

/// "-1.5", "-2 + 3j".
std::string format_complex(std::complex<double> value, int precision = 6);

/// "-1, -2 + 3j, -2 - 3j".
std::string format_complex_list(const Eigen::VectorXcd& values, int precision = 6);

}  // namespace smc
