// Directed-rounded point values of the elementary functions used by the interval functions.
//
// lower(f, x) <= f(x) <= upper(f, x) for every double x in f's domain (NaN outside it).
// Today every kernel is MPFR's correctly rounded one; a faster kernel may replace a function here only
// with a rigorous error bound and a test against mpfr_kernels over >= 1e5 random samples.
#pragma once

#include "numerics/mpfr_kernels.hpp"

namespace sliver::point_kernels {

using Function = mpfr_kernels::Function;

inline double lower(Function f, double x) { return mpfr_kernels::lower(f, x); }
inline double upper(Function f, double x) { return mpfr_kernels::upper(f, x); }

}  // namespace sliver::point_kernels
