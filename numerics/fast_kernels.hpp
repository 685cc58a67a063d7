// Fast rigorous enclosures of exp, log, sin, cos, tan, atan, tanh and sigmoid at one double.
//
// enclose(f, x) returns doubles lower <= f(x) <= upper, proven, not measured:
//  * the argument reduction uses constants split into doubles with enclosed tails (ln2/128, pi/2 in
//    three parts, tables 2^(j/128), log(c), atan(j/32)), all computed once with MPFR in directed
//    rounding at 256 bits, so every table entry is an enclosure by construction;
//  * the reduced function is a Taylor polynomial whose last coefficient is an interval that contains
//    the Lagrange remainder coefficient f^(n)(xi)/n! over the whole reduced range (or the alternating
//    series bound for atan), so truncation is inside the result, not estimated;
//  * every operation is rounded in the direction its bound needs: the CPU rounds upward (sliver's
//    convention, numerics/rounding.hpp), lower bounds are computed as -((-a) op b), and the steps
//    whose exactness the analysis uses (Fast2Sum, the FMA remainder of a product or quotient) are
//    bracketed by both roundings, so exactness only makes the result tighter, never valid;
//  * outside the proven domain (|x| > 2^40 for sin/cos/tan, x near the overflow or underflow limits
//    of exp, subnormal or non-positive log arguments, arguments so close to a multiple of pi/2 that
//    the double-double reduction loses relative accuracy, NaN, infinities, expm1 and log1p) the
//    kernels defer to the correctly rounded MPFR kernels (numerics/mpfr_kernels.hpp).
// Tightness (soundness does not depend on it): one final directed rounding dominates, so the bounds
// are usually the correctly rounded ones; measured maximum overestimation against them is 1 ulp
// (tan: 2) over more than 1e7 samples, and tests/test_point_kernels.cpp asserts it (project bound: 4).
// Valid in any rounding mode: a call switches the SSE rounding mode to upward itself when the
// caller has not (interval code already holds sliver::UpwardRounding, so no switch happens there).
// On an x86-64 CPU without FMA every function takes the MPFR path (same results, slower).
#pragma once

#include "numerics/mpfr_kernels.hpp"

namespace sliver::fast_kernels {

using Function = mpfr_kernels::Function;

struct Bounds {
  double lower;
  double upper;
};

// lower <= f(x) <= upper; NaN bounds outside f's domain (as mpfr_kernels).
Bounds enclose(Function f, double x);
double lower(Function f, double x);
double upper(Function f, double x);

// [lower f(a), upper f(b)] for a nondecreasing f (exp, log, atan, tanh, sigmoid), a <= b.
Bounds increasing_range(Function f, double a, double b);

// The range of sin or cos over [a, b] (a <= b finite): the hull of the endpoint enclosures, widened
// to 1 (or -1) where a maximum (minimum) may lie inside, within [-1, 1].
Bounds periodic_range(Function f, double a, double b);

// The range of tan over [a, b] (a <= b finite): (-inf, inf) if a pole (k + 1/2)pi may lie inside,
// else [lower tan(a), upper tan(b)].
Bounds tan_range(double a, double b);

// The fast kernel alone: NaN bounds where it defers to MPFR (for tests and coverage checks).
Bounds try_enclose(Function f, double x);

// True when this CPU runs the fast kernels (false: every call is answered by MPFR).
bool fast_path_available();

}  // namespace sliver::fast_kernels
