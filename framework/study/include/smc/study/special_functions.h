#pragma once
/// @file special_functions.h
/// The regularized incomplete beta function and the Student t distribution it gives: what the
/// p-value of a rank correlation needs (statistics.h), in double precision and with no
/// dependence on a library outside the C++ standard one.

namespace smc::study {

/// The regularized incomplete beta function I_x(a, b) = B(x; a, b) / B(a, b), for a, b > 0
/// and x in [0, 1]: 0 at x = 0, 1 at x = 1, increasing in x. Evaluated by its continued
/// fraction (modified Lentz), on x or, by I_x(a, b) = 1 − I_{1−x}(b, a), on 1 − x, whichever
/// converges fast. Relative accuracy about 1e-13 for a and b up to a few hundred, and the tails
/// (values down to about 1e-300) keep it; it degrades as a ln x + b ln(1 − x) − ln B(a, b)
/// grows, since its rounding is in an exponent (about 1e-10 at a = b = 10⁶).
/// @throws InvalidArgument when a or b is not a positive finite number or x is not in [0, 1]
///         (NaN included).
double regularized_incomplete_beta(double a, double b, double x);

/// The CDF of Student's t distribution with `dof` degrees of freedom (dof > 0, not
/// necessarily whole) at t: P(T ≤ t). ±infinity give 0 and 1.
/// @throws InvalidArgument when dof is not a positive finite number or t is NaN.
double student_t_cdf(double t, double dof);

/// The two-sided tail of Student's t: P(|T| ≥ |t|) = I_{dof/(dof+t²)}(dof/2, 1/2), computed
/// directly (not as 1 − CDF), so that a tiny p-value keeps its digits. 1 at t = 0, 0 at ±∞.
/// @throws InvalidArgument as student_t_cdf().
double student_t_two_sided(double t, double dof);

}  // namespace smc::study
