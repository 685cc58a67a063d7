// Scalar functions a Tape needs beyond the numerics/interval.hpp vocabulary: the point (double)
// versions of sign, sigmoid, spow, pow_int, pow (IEEE 1788 domain), min, max, and the internal
// derivative ops select, jump, abs_pow for double and Interval.
//
// Semantics (the same for every type; Interval versions enclose the double ones over a box):
//   select(c, p, n) = p if c > 0, n if c < 0, else hull(p, n) (double: (p + n) / 2)
//   jump(u)         = 0 if 0 is not in u, else the entire line (double: NaN at u == 0)
//   abs_pow(x, a)   = |x|^a with the limits at x = 0: 0 (a > 0), 1 (a = 0), +inf (a < 0)
//   pow(x, y)       defined for x > 0, or x = 0 and y > 0 (NaN / empty elsewhere)
//   pow_int(x, n)   undefined at x = 0 for n < 0 (NaN / empty there)
// Point versions use libm: a heuristic, never a bound.
#pragma once

#include <cmath>
#include <limits>

#include "numerics/interval.hpp"

namespace sliver::expr::point {

inline double sqr(double x) { return x * x; }
inline double sign(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : (x == 0 ? 0.0 : x)); }
inline double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }
inline double min(double a, double b) { return (a != a || b != b) ? a + b : (a < b ? a : b); }
inline double max(double a, double b) { return (a != a || b != b) ? a + b : (a > b ? a : b); }
inline double pow(double x, double y) {
  if (x > 0) return std::pow(x, y);
  if (x == 0 && y > 0) return 0.0;
  return std::numeric_limits<double>::quiet_NaN();
}
// std::pow(NaN, 0) is 1: an undefined argument must stay undefined (NaN) through x^0.
inline double pow_int(double x, int n) {
  if ((n < 0 && x == 0) || x != x) return std::numeric_limits<double>::quiet_NaN();
  return std::pow(x, n);
}
inline double abs_pow(double x, double a) {  // pow(0, a<0) = +inf
  return x != x ? x : std::pow(std::fabs(x), a);
}
inline double spow(double x, double a) {
  if (x != x) return x;
  if (x == 0) return 0.0;
  const double m = std::pow(std::fabs(x), a);
  return x > 0 ? m : -m;
}
inline double select(double c, double p, double n) {
  if (c > 0) return p;
  if (c < 0) return n;
  if (c == 0) return 0.5 * (p + n);
  return c;  // NaN
}
inline double jump(double u) { return u != 0 && u == u ? 0.0 : std::numeric_limits<double>::quiet_NaN(); }

}  // namespace sliver::expr::point

namespace sliver::expr::interval_ops {

// Call inside an UpwardRounding scope, like every Interval operation.
inline Interval select(const Interval& c, const Interval& p, const Interval& n) {
  if (is_empty(c)) return c;
  if (c.lower() > 0) return p;
  if (c.upper() < 0) return n;
  return hull(p, n);
}

inline Interval jump(const Interval& u) {
  if (is_empty(u)) return u;
  return zero_in(u) ? entire_interval() : Interval(0.0);
}

// |x|^a with the limit values at x = 0.
inline Interval abs_pow(const Interval& x, const Interval& a) {
  if (is_empty(x) || is_empty(a)) return empty_interval();
  const Interval m = sliver::abs(x);
  if (m.upper() > 0) return sliver::pow(m, a);  // pow's corner limits at 0 are exactly abs_pow's values
  // x = [0, 0]: the limit values for the exponents in a; "+inf" as [max double, inf] keeps
  // products with 0 at 0 (a derivative factor times a zero step is 0, not NaN).
  constexpr double kMax = std::numeric_limits<double>::max();
  double lo = kInf, hi = -kInf;
  if (a.upper() > 0) lo = 0.0, hi = std::max(hi, 0.0);
  if (zero_in(a)) lo = std::min(lo, 1.0), hi = std::max(hi, 1.0);
  if (a.lower() < 0) lo = std::min(lo, kMax), hi = kInf;
  return Interval(lo, hi, true);
}

}  // namespace sliver::expr::interval_ops
