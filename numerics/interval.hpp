// sliver::Interval — closed real intervals [lo, hi] with double bounds, on Boost.Interval.
//
// Soundness invariant: for every operation op and all real x in X, y in Y, op(x, y) lies in op(X, Y).
// How it holds:
//  * + - * / sqr sqrt and integer powers are Boost.Interval with the rounded_arith_opp policy: every
//    bound is computed with the CPU rounding upward (lower bounds as -((-a) op b)). The mode is not
//    switched per operation: callers hold an UpwardRounding scope (numerics/rounding.hpp).
//    (Boost's rounded_arith_std is miscompiled by GCC 12 at -O1..-O3 and is never used.)
//  * exp, log, sin, cos, tan, atan, tanh, sigmoid and real powers get their endpoint values from
//    correctly rounded kernels (MPFR with directed rounding, or sliver's own kernels with a rigorous
//    remainder); libm is never trusted. Boost's rounded_transc_* policies are never used.
//  * Empty set: both bounds NaN (Boost checking_base). Empty propagates through every operation.
//  * Domains follow IEEE 1788 set semantics: sqrt([-1,4]) = [0,2]; log([-2,-1]) = empty;
//    [1,2]/[0,4] = [0.25, +inf]; 0/[0,7] = [0,0]; [-1,0]/[0,1] = [-inf,0]; [0,0]/[0,0] = empty.
#pragma once

#include <boost/numeric/interval/arith.hpp>
#include <boost/numeric/interval/arith2.hpp>
#include <boost/numeric/interval/checking.hpp>
#include <boost/numeric/interval/hw_rounding.hpp>
#include <boost/numeric/interval/interval.hpp>
#include <boost/numeric/interval/policies.hpp>
#include <boost/numeric/interval/rounded_arith.hpp>
#include <boost/numeric/interval/utility.hpp>
#include <algorithm>
#include <cfloat>
#include <limits>

#include "numerics/rounding.hpp"

namespace sliver {

namespace detail {
// Boost's rounded_arith_opp passes every rounded result through a volatile double, which only
// matters where double arithmetic may carry excess precision (x87). Where it cannot
// (FLT_EVAL_METHOD == 0: SSE2 on x86-64, AArch64), the four operations and conversions return the
// upward-rounded result directly: the same bounds, without a store and a load per bound. The
// operations that switch the mode themselves (sqrt, median) keep Boost's form. Sign-dependent
// folds such as x * (-y) -> -(x * y), which directed rounding forbids, stay off under the
// project's -frounding-math.
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD == 0
struct UpwardArithmetic : boost::numeric::interval_lib::rounded_arith_opp<double> {
  template <class U>
  double conv_down(const U& v) { return -static_cast<double>(-v); }
  template <class U>
  double conv_up(const U& v) { return static_cast<double>(v); }
  double add_down(double x, double y) { return -((-x) - y); }
  double sub_down(double x, double y) { return -(y - x); }
  double mul_down(double x, double y) { return -(x * (-y)); }
  double div_down(double x, double y) { return -(x / (-y)); }
  double add_up(double x, double y) { return x + y; }
  double sub_up(double x, double y) { return x - y; }
  double mul_up(double x, double y) { return x * y; }
  double div_up(double x, double y) { return x / y; }
};
#else
using UpwardArithmetic = boost::numeric::interval_lib::rounded_arith_opp<double>;
#endif
using IntervalRounding = boost::numeric::interval_lib::save_state_nothing<UpwardArithmetic>;
using IntervalPolicies =
    boost::numeric::interval_lib::policies<IntervalRounding, boost::numeric::interval_lib::checking_base<double>>;
}  // namespace detail

using Interval = boost::numeric::interval<double, detail::IntervalPolicies>;

}  // namespace sliver

namespace boost::numeric {
// Interval / Interval, tightest as IEEE 1788 says. Boost's own division returns the entire line when a
// bound of the numerator is 0 and the divisor touches 0 from one side ([-1,0]/[0,1]); the result is
// [-inf, 0] there. Declared here, before any use, so that every translation unit uses it.
template <>
sliver::Interval operator/(const sliver::Interval& x, const sliver::Interval& y);
}  // namespace boost::numeric

namespace sliver {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Boost's own functions, part of sliver's interval vocabulary.
using boost::numeric::abs;
using boost::numeric::empty;
using boost::numeric::hull;
using boost::numeric::intersect;
using boost::numeric::max;
using boost::numeric::min;
using boost::numeric::square;
inline Interval sqr(const Interval& x) { return boost::numeric::square(x); }
using boost::numeric::sqrt;
using boost::numeric::width;
using boost::numeric::zero_in;

inline Interval empty_interval() { return Interval::empty(); }
inline Interval entire_interval() { return Interval(-kInf, kInf); }
inline bool is_empty(const Interval& x) { return boost::numeric::empty(x); }
inline bool is_bounded(const Interval& x) { return x.lower() > -kInf && x.upper() < kInf; }
inline bool contains(const Interval& x, double v) { return x.lower() <= v && v <= x.upper(); }
inline bool is_subset(const Interval& inner, const Interval& outer) {
  return is_empty(inner) || (outer.lower() <= inner.lower() && inner.upper() <= outer.upper());
}

// Midpoint, rounded to nearest (a heuristic point, not an enclosure); finite for any nonempty interval.
// Bounded x inline (every box side, many times per box); the rest out of line.
double midpoint_unbounded(const Interval& x);
inline double midpoint(const Interval& x) {
  const double l = x.lower(), u = x.upper();
  if (!(l > -kInf && u < kInf)) return midpoint_unbounded(x);  // also an empty x (NaN bounds)
  const double m = l * 0.5 + u * 0.5;  // no overflow; inside [l, u] in any rounding mode
  return std::clamp(m, l, u);
}
// An upper bound of the radius (hi - lo)/2, so [mid - rad, mid + rad] contains x.
double radius_upper(const Interval& x);
// Magnitude max |x| and mignitude min |x|.
inline double mag(const Interval& x) { return std::max(-x.lower(), x.upper()); }
double mig(const Interval& x);

// x^n for integer n, tightest (IEEE 1788 pown): x^0 = 1 for nonempty x; negative n via 1/x^|n|
// with set semantics ([0,1]^-2 = [1, inf], [0,0]^-1 = empty).
Interval pow_int(const Interval& x, int n);
// x^y for real y, defined where x > 0, or x = 0 and y > 0; hull over the defined part (IEEE 1788 pow).
Interval pow(const Interval& x, const Interval& y);
// Signed power ⌈x⌋^a = |x|^a · sign(x), with ⌈0⌋^a = 0 (the HOSM / terminal-SMC convention).
Interval spow(const Interval& x, const Interval& a);

Interval exp(const Interval& x);
Interval log(const Interval& x);
Interval sin(const Interval& x);
Interval cos(const Interval& x);
Interval tan(const Interval& x);
Interval atan(const Interval& x);
Interval tanh(const Interval& x);
// 1 / (1 + exp(-x)).
Interval sigmoid(const Interval& x);

// Set-valued sign: the hull of {sign(x) : x in X}; sign([-1, 2]) = [-1, 1], sign([0, 2]) = [0, 1].
Interval sign(const Interval& x);
// The three-valued sign of the interval SMC law (paper 000): 1 if inf > 0, -1 if sup < 0, else 0.
int definite_sign(const Interval& x);

// Enclosure of pi.
Interval pi_interval();

}  // namespace sliver
