#pragma once
/// @file sliding_poles.h
/// The checks on the requested sliding poles that the pole-assigning designers (pole_placement,
/// eigenstructure) share, each refusal naming the designer. How a complex pole finds its
/// conjugate is each designer's own (pole_placement pairs them in any order, eigenstructure
/// wants them adjacent), so it stays with the designer.

#include <smc/core/parameters.h>
#include <smc/linalg/regular_form.h>
#include <Eigen/Core>
#include <complex>
#include <string>

namespace smc::designer {

/// The `poles` parameter: the n − m sliding poles, complex ones as [re, im].
ParameterSpec poles_parameter();

/// @throws ParameterError (`designer`.poles) if a pole is NaN or infinite.
void check_finite_poles(const Eigen::VectorXcd& poles, const std::string& designer);

/// @throws ParameterError (`designer`.poles) if `pole` is not in the open left half plane.
void check_stable_pole(std::complex<double> pole, const std::string& designer);

/// @throws InvalidArgument (the message starting with `designer`) if A11 is not (n−m)×(n−m) or
///         A12 not (n−m)×m.
void check_regular_form(const linalg::RegularForm& rf, const std::string& designer);

/// @throws ParameterError (`designer`.poles) unless there are n − m poles for `rf`.
void check_pole_count(const Eigen::VectorXcd& poles, const linalg::RegularForm& rf,
                      const std::string& designer);

/// The sliding poles of a `poles` parameter: each complex entry, [re, im], followed by its
/// conjugate.
/// @throws ParameterError (`designer`.poles) unless that makes `want` (n − m) poles.
Eigen::VectorXcd sliding_poles_of(const Eigen::VectorXcd& given, Eigen::Index want,
                                  const std::string& designer);

}  // namespace smc::designer
