// sliver::MidRad — midpoint-radius enclosures x in [mid - rad, mid + rad], for evaluating polynomials
// at points (numerics/expanded_polynomials.hpp, which sums them).
//
// At a point (and at decimal constants, whose enclosures are a few ulps wide) arithmetic on this
// form costs a handful of branch-free flops, where Interval pays Boost's emptiness tests and sign
// cases, and the enclosures stay within a few ulps of the interval ones. (Over wide operands a
// midpoint-radius product overestimates, up to 1.5 times: Interval is the form for boxes.)
//
// Soundness invariant: every operation's exact result, for all values of its operands in their
// enclosures, lies in its result's enclosure. Callers hold an UpwardRounding scope
// (numerics/rounding.hpp): a midpoint is rounded upward, so it exceeds the exact value by less than
// one gap between doubles, at most rounding_error(mid) = 2^-51 |mid| + 2^-1074, which goes into the
// radius, itself a sum and product of non-negative terms rounded upward.
// Not representable: emptiness and half-lines. An empty or unbounded operand, an overflow, or a NaN
// gives an unbounded form (rad = +inf or NaN), which converts back to the whole line: still an
// enclosure of every value, never a narrower claim.
#pragma once

#include <cmath>

#include "numerics/interval.hpp"

namespace sliver {

class MidRad {
 public:
  MidRad() = default;  // the exact constant 0
  // The exact point c (finite c; otherwise unbounded).
  explicit MidRad(double c) : mid_(c), rad_(std::isfinite(c) ? 0.0 : kInf) {}
  MidRad(double mid, double rad) : mid_(mid), rad_(rad) {}
  // An enclosure of x (outward: the radius is rounded upward). Needs UpwardRounding.
  static MidRad from_interval(const Interval& x);
  // [mid - rad, mid + rad] rounded outward; the whole line when not bounded. Needs UpwardRounding.
  Interval to_interval() const {
    const double hi = mid_ + rad_;
    const double minus_lo = rad_ - mid_;
    if (!(hi < kInf && minus_lo < kInf)) return entire_interval();  // also NaN
    return Interval(-minus_lo, hi, true);
  }
  double mid() const { return mid_; }
  double rad() const { return rad_; }

  // Bound of the error of an upward-rounded result v: 2^-51 |v| + 2^-1074.
  static double rounding_error(double v) { return std::fabs(v) * 0x1p-51 + 0x1p-1074; }

 private:
  double mid_ = 0.0;
  double rad_ = 0.0;
};

// x times the exact point c: (a + e) c = ac + ec.
inline MidRad times_point(const MidRad& x, double c) {
  const double m = x.mid() * c;
  return MidRad(m, std::fabs(c) * x.rad() + MidRad::rounding_error(m));
}

}  // namespace sliver
