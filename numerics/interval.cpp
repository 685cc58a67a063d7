#include "numerics/interval.hpp"

#include <algorithm>
#include <cmath>

#include "numerics/mpfr_kernels.hpp"
#include "numerics/point_kernels.hpp"

namespace sliver {
namespace {

using point_kernels::Function;
using mpfr_kernels::Direction;

double kernel_lower(Function f, double x) { return point_kernels::lower(f, x); }
double kernel_upper(Function f, double x) { return point_kernels::upper(f, x); }

// A nondecreasing function applied to a nonempty interval inside its domain.
Interval increasing(Function f, const Interval& x) {
  return Interval(kernel_lower(f, x.lower()), kernel_upper(f, x.upper()), true);
}

}  // namespace

double midpoint(const Interval& x) {
  if (is_empty(x)) return std::numeric_limits<double>::quiet_NaN();
  const double l = x.lower(), u = x.upper();
  if (l == -kInf && u == kInf) return 0.0;
  constexpr double kMax = std::numeric_limits<double>::max();
  if (l == -kInf) return u > 0 ? 0.0 : std::max(-kMax, u == 0 ? -1.0 : 2.0 * u);
  if (u == kInf) return l < 0 ? 0.0 : std::min(kMax, l == 0 ? 1.0 : 2.0 * l);
  const double m = l * 0.5 + u * 0.5;  // no overflow; inside [l, u] in any rounding mode
  return std::clamp(m, l, u);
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
  const double lo = x.lower() <= 0 ? -kInf : kernel_lower(Function::log, x.lower());
  return Interval(lo, kernel_upper(Function::log, x.upper()), true);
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
// minima at (1 + 2k)pi.
Interval periodic(Function f, const Interval& x, double max_offset, double min_offset) {
  if (is_empty(x)) return x;
  const double a = x.lower(), b = x.upper();
  if (!std::isfinite(a) || !std::isfinite(b) || b - a >= 7.0) return Interval(-1.0, 1.0);
  double lo = std::min(kernel_lower(f, a), kernel_lower(f, b));
  double hi = std::max(kernel_upper(f, a), kernel_upper(f, b));
  if (a != b) {
    if (mpfr_kernels::may_contain_pi_multiple(a, b, max_offset, 2.0)) hi = 1.0;
    if (mpfr_kernels::may_contain_pi_multiple(a, b, min_offset, 2.0)) lo = -1.0;
  }
  return Interval(std::max(lo, -1.0), std::min(hi, 1.0), true);
}

}  // namespace

Interval sin(const Interval& x) { return periodic(Function::sin, x, 0.5, -0.5); }
Interval cos(const Interval& x) { return periodic(Function::cos, x, 0.0, 1.0); }

Interval tan(const Interval& x) {
  if (is_empty(x)) return x;
  const double a = x.lower(), b = x.upper();
  if (!std::isfinite(a) || !std::isfinite(b) || b - a >= 3.5) return entire_interval();
  // A pole at (1/2 + k)pi inside [a, b] makes the range unbounded; between poles tan increases.
  if (mpfr_kernels::may_contain_pi_multiple(a, b, 0.5, 1.0)) return entire_interval();
  return Interval(kernel_lower(Function::tan, a), kernel_upper(Function::tan, b), true);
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
