#include "numerics/interval.hpp"

#include <algorithm>
#include <cmath>

#include "numerics/fast_kernels.hpp"
#include "numerics/mpfr_kernels.hpp"
#include "numerics/point_kernels.hpp"

namespace boost::numeric {

template <>
sliver::Interval operator/(const sliver::Interval& x, const sliver::Interval& y) {
  using sliver::Interval;
  using sliver::kInf;
  if (sliver::is_empty(x) || sliver::is_empty(y)) return Interval::empty();
  // Zero bounds come out as +0 (the quotients above may give -0, which prints as "-0").
  auto plus_zero = [](double v) { return v == 0 ? 0.0 : v; };
  const double yl = y.lower(), yu = y.upper();
  if (yl > 0 || yu < 0) {
    const Interval q = interval_lib::detail::div_non_zero(x, y);
    return Interval(plus_zero(q.lower()), plus_zero(q.upper()), true);
  }
  if (yl == 0 && yu == 0) return Interval::empty();
  const double xl = x.lower(), xu = x.upper();
  if (xl == 0 && xu == 0) return Interval(0.0);
  // The divisor touches 0: 1/y is unbounded on the side(s) where y meets 0. The quotient is one ray
  // when the divisor keeps one sign and the numerator keeps one sign, 0 included ([-1,0]/[0,1] is
  // [-inf,0]); every other case reaches both infinities.
  sliver::detail::IntervalRounding rnd;
  if (yl == 0) {  // y = [0, yu], yu > 0
    if (xu <= 0) return Interval(-kInf, plus_zero(rnd.div_up(xu, yu)), true);
    if (xl >= 0) return Interval(plus_zero(rnd.div_down(xl, yu)), kInf, true);
  } else if (yu == 0) {  // y = [yl, 0], yl < 0
    if (xu <= 0) return Interval(plus_zero(rnd.div_down(xu, yl)), kInf, true);
    if (xl >= 0) return Interval(-kInf, plus_zero(rnd.div_up(xl, yl)), true);
  }
  return sliver::entire_interval();
}

}  // namespace boost::numeric

namespace sliver {
namespace {

using point_kernels::Function;
using mpfr_kernels::Direction;

// Point bounds: sliver's fast rigorous kernels (MPFR where they do not apply), numerics/point_kernels.hpp.
double kernel_upper(Function f, double x) { return point_kernels::upper(f, x); }

// A nondecreasing function applied to a nonempty interval inside its domain (both endpoints in one
// call of the fast kernels).
Interval increasing(Function f, const Interval& x) {
  const fast_kernels::Bounds b = fast_kernels::increasing_range(f, x.lower(), x.upper());
  return Interval(b.lower, b.upper, true);
}

}  // namespace

double midpoint_unbounded(const Interval& x) {
  if (is_empty(x)) return std::numeric_limits<double>::quiet_NaN();
  const double l = x.lower(), u = x.upper();
  if (l == -kInf && u == kInf) return 0.0;
  constexpr double kMax = std::numeric_limits<double>::max();
  if (l == -kInf) return u > 0 ? 0.0 : std::max(-kMax, u == 0 ? -1.0 : 2.0 * u);
  if (u == kInf) return l < 0 ? 0.0 : std::min(kMax, l == 0 ? 1.0 : 2.0 * l);
  return midpoint(x);  // bounded after all: the inline formula
}

double radius_upper(const Interval& x) {
  if (is_empty(x)) return std::numeric_limits<double>::quiet_NaN();
  const double m = midpoint(x);
  UpwardRounding up;
  return std::max(m - x.lower(), x.upper() - m);
}

double mig(const Interval& x) {
  if (x.lower() > 0) return x.lower();
  if (x.upper() < 0) return -x.upper();
  return 0.0;
}

Interval pi_interval() { return Interval(mpfr_kernels::pi_lower(), mpfr_kernels::pi_upper(), true); }

Interval pow_int(const Interval& x, int n) {
  if (is_empty(x)) return x;
  if (n == 0) return Interval(1.0);
  if (n == 1) return x;
  if (n == 2) return sqr(x);
  const double a = x.lower(), b = x.upper();
  // Cubes and fourth powers of bounded intervals by outward-rounded products (a few ulps, no MPFR
  // call: they are the common powers in polynomial Lyapunov conditions); other powers tightest.
  if ((n == 3 || n == 4) && is_bounded(x)) {
    if (n == 4) return sqr(sqr(x));
    if (a >= 0 || b <= 0) return sqr(x) * x;  // monotone, and x^2 * x keeps the sign exactly
    return Interval((sqr(Interval(a)) * a).lower(), (sqr(Interval(b)) * b).upper(), true);
  }
  auto dn = [](double v, long k) { return mpfr_kernels::pown_directed(v, k, Direction::down); };
  auto up = [](double v, long k) { return mpfr_kernels::pown_directed(v, k, Direction::up); };
  const bool even = (n % 2) == 0;
  if (n > 0) {
    if (!even) return Interval(dn(a, n), up(b, n), true);
    if (a >= 0) return Interval(dn(a, n), up(b, n), true);
    if (b <= 0) return Interval(dn(b, n), up(a, n), true);
    return Interval(0.0, std::max(up(a, n), up(b, n)), true);
  }
  // n < 0: x^n = 1/x^|n| on x != 0.
  if (a == 0 && b == 0) return empty_interval();
  if (a > 0) return Interval(dn(b, n), up(a, n), true);   // decreasing on x > 0
  if (b < 0) {
    if (even) return Interval(dn(a, n), up(b, n), true);  // increasing on x < 0
    return Interval(dn(b, n), up(a, n), true);            // decreasing on x < 0
  }
  // 0 in x.
  if (a == 0) return Interval(dn(b, n), kInf, true);
  if (b == 0) return even ? Interval(dn(a, n), kInf, true) : Interval(-kInf, up(a, n), true);
  if (even) return Interval(std::min(dn(a, n), dn(b, n)), kInf, true);
  return entire_interval();
}

namespace {

// x^y over x >= 0 (x already intersected with [0, inf)), IEEE 1788 pow semantics.
Interval pow_nonnegative_base(const Interval& x, const Interval& y) {
  if (is_empty(x) || is_empty(y)) return empty_interval();
  if (x.upper() == 0) return y.upper() > 0 ? Interval(0.0) : empty_interval();
  double lo = kInf, hi = -kInf;
  // x^y is monotone in x for fixed y and in y for fixed x (on x > 0), so its bounds over the box are
  // attained (as values or limits) at the corners.
  for (double xv : {x.lower(), x.upper()}) {
    for (double yv : {y.lower(), y.upper()}) {
      double l, h;
      if (xv == 0) {
        // Limit as x -> 0+ (the point x = 0 itself only counts for y > 0, where it is also 0).
        l = h = yv > 0 ? 0.0 : (yv == 0 ? 1.0 : kInf);
      } else {
        l = mpfr_kernels::pow_directed(xv, yv, Direction::down);
        h = mpfr_kernels::pow_directed(xv, yv, Direction::up);
      }
      lo = std::min(lo, l);
      hi = std::max(hi, h);
    }
  }
  return Interval(lo, hi, true);
}

}  // namespace

Interval pow(const Interval& x, const Interval& y) {
  if (is_empty(x) || is_empty(y) || x.upper() < 0) return empty_interval();
  return pow_nonnegative_base(Interval(std::max(0.0, x.lower()), x.upper(), true), y);
}

Interval spow(const Interval& x, const Interval& a) {
  if (is_empty(x) || is_empty(a)) return empty_interval();
  Interval result = empty_interval();
  if (x.upper() > 0) result = pow_nonnegative_base(Interval(std::max(0.0, x.lower()), x.upper(), true), a);
  if (x.lower() < 0) {
    const Interval negative = -pow_nonnegative_base(Interval(std::max(0.0, -x.upper()), -x.lower(), true), a);
    result = is_empty(result) ? negative : hull(result, negative);
  }
  if (zero_in(x)) result = is_empty(result) ? Interval(0.0) : hull(result, Interval(0.0));
  return result;
}

Interval exp(const Interval& x) {
  if (is_empty(x)) return x;
  return increasing(Function::exp, x);
}

Interval log(const Interval& x) {
  if (is_empty(x) || x.upper() <= 0) return empty_interval();
  if (x.lower() <= 0) return Interval(-kInf, kernel_upper(Function::log, x.upper()), true);
  return increasing(Function::log, x);
}

Interval atan(const Interval& x) {
  if (is_empty(x)) return x;
  return increasing(Function::atan, x);
}

Interval tanh(const Interval& x) {
  if (is_empty(x)) return x;
  return increasing(Function::tanh, x);
}

Interval sigmoid(const Interval& x) {
  if (is_empty(x)) return x;
  return increasing(Function::sigmoid, x);
}

namespace {

// sin or cos over [a, b]: the endpoint values, widened to +-1 where an extremum may lie inside.
// Extrema of sin: maxima at (1/2 + 2k)pi, minima at (-1/2 + 2k)pi; of cos: maxima at 2k pi,
// minima at (1 + 2k)pi. fast_kernels::periodic_range finds them from the quadrants of its rigorous
// argument reduction (and falls back to mpfr_kernels::may_contain_pi_multiple where it has none).
Interval periodic(Function f, const Interval& x) {
  if (is_empty(x)) return x;
  const double a = x.lower(), b = x.upper();
  if (!std::isfinite(a) || !std::isfinite(b) || b - a >= 7.0) return Interval(-1.0, 1.0);
  const fast_kernels::Bounds r = fast_kernels::periodic_range(f, a, b);
  return Interval(r.lower, r.upper, true);
}

}  // namespace

Interval sin(const Interval& x) { return periodic(Function::sin, x); }
Interval cos(const Interval& x) { return periodic(Function::cos, x); }

Interval tan(const Interval& x) {
  if (is_empty(x)) return x;
  const double a = x.lower(), b = x.upper();
  if (!std::isfinite(a) || !std::isfinite(b) || b - a >= 3.5) return entire_interval();
  // A pole at (1/2 + k)pi inside [a, b] makes the range unbounded; between poles tan increases.
  const fast_kernels::Bounds r = fast_kernels::tan_range(a, b);
  return Interval(r.lower, r.upper, true);
}

Interval sign(const Interval& x) {
  if (is_empty(x)) return x;
  auto s = [](double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); };
  return Interval(s(x.lower()), s(x.upper()), true);
}

int definite_sign(const Interval& x) {
  if (x.lower() > 0) return 1;
  if (x.upper() < 0) return -1;
  return 0;
}

}  // namespace sliver
