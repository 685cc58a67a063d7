// Directed-rounded point values of the elementary functions used by the interval functions.
//
// lower(f, x) <= f(x) <= upper(f, x) for every double x in f's domain (NaN outside it), proven.
// exp, log, sin, cos, tan, atan, tanh and sigmoid use sliver's own kernels (numerics/fast_kernels.hpp:
// argument reduction with enclosed constants, Taylor polynomials with an enclosed Lagrange remainder,
// every operation directed), at most 4 ulps wider than the correctly rounded bounds; expm1, log1p,
// and the arguments those kernels do not cover, use MPFR's correctly rounded kernels. Any rounding
// mode on entry. tests/test_point_kernels.cpp checks every kernel against MPFR on >= 1e5 samples.
#pragma once

#include "numerics/fast_kernels.hpp"
#include "numerics/mpfr_kernels.hpp"

namespace sliver::point_kernels {

using Function = mpfr_kernels::Function;
using Bounds = fast_kernels::Bounds;

inline double lower(Function f, double x) { return fast_kernels::lower(f, x); }
inline double upper(Function f, double x) { return fast_kernels::upper(f, x); }
// Both bounds at once (cheaper than two calls for sin, cos, tan, atan, tanh, sigmoid).
inline Bounds enclose(Function f, double x) { return fast_kernels::enclose(f, x); }

}  // namespace sliver::point_kernels
