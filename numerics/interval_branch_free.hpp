// Interval negation, +, -, * and square without branches on signs, for the tape's inner loop
// (numerics/tape_evaluate.hpp), where Boost's sign cases and emptiness tests cost more than the
// arithmetic and their branches follow the signs of the box, which change from box to box.
//
// Each returns the set Boost.Interval's operator returns (numerics/interval.hpp; zeros may differ in
// sign), with the same upward-rounded bounds (lower bounds as -((-a) op b)): a product is the
// largest and smallest of the four corner products, all computed (each dominated corner rounds to
// no more than the corner that dominates it, so the extremes are Boost's). Callers hold an
// UpwardRounding scope. Empty operands (NaN bounds) give empty results. A product with a bound that
// is not finite goes to Boost: 0 * inf is NaN, which the maxima below would drop or keep by
// argument order, while Boost decides those cases by sign.
#pragma once

#include <algorithm>
#include <cmath>

#include "numerics/interval.hpp"

namespace sliver::branch_free {

inline Interval neg(const Interval& a) { return Interval(-a.upper(), -a.lower(), true); }

inline Interval add(const Interval& a, const Interval& b) {
  return Interval(-((-a.lower()) - b.lower()), a.upper() + b.upper(), true);
}

inline Interval sub(const Interval& a, const Interval& b) {
  return Interval(-((-a.lower()) + b.upper()), a.upper() - b.lower(), true);
}

inline Interval mul(const Interval& a, const Interval& b) {
  const double al = a.lower(), ah = a.upper(), bl = b.lower(), bh = b.upper();
  // All four finite (a sum with an infinity or a NaN is not finite; one that overflows only sends
  // a finite product to Boost).
  if (!std::isfinite((al + ah) + (bl + bh))) return a * b;
  const double hi = std::max(std::max(al * bl, ah * bh), std::max(al * bh, ah * bl));
  const double minus_lo = std::max(std::max((-al) * bl, (-ah) * bh), std::max((-al) * bh, (-ah) * bl));
  return Interval(-minus_lo, hi, true);
}

inline Interval sqr(const Interval& a) {
  const double l = a.lower(), h = a.upper();
  if (!(l <= h)) return sliver::sqr(a);  // empty
  const double nearest = l > 0 ? l : (h < 0 ? -h : 0.0);  // the distance from 0 to a
  return Interval(-((-nearest) * nearest), std::max(l * l, h * h), true);
}

}  // namespace sliver::branch_free
