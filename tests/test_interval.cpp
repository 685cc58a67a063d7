// Interval arithmetic: IEEE 1788 set semantics, outward rounding, sign functions, decimal enclosure.
#include <catch2/catch.hpp>

#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "numerics/decimal.hpp"
#include "numerics/eigen_interval.hpp"
#include "numerics/interval.hpp"

using namespace sliver;

// Keeps the compiler from folding constant arithmetic at compile time.
[[gnu::noinline]] static double opaque(double v) { return v; }

TEST_CASE("arithmetic rounds outward in the Release build") {
  UpwardRounding up;
  const Interval third = Interval(opaque(1.0)) / Interval(opaque(3.0));
  REQUIRE(third.lower() < third.upper());
  REQUIRE(std::nextafter(third.lower(), 1.0) == third.upper());
  const Interval tenth = enclose_decimal("0.1");
  REQUIRE(tenth.lower() < tenth.upper());
  const Interval s = tenth + tenth + tenth;
  REQUIRE(s.lower() < 0.3);  // 3/10 lies inside; the double 0.3 is below 3/10
  REQUIRE(s.upper() >= 0.30000000000000004);  // the double 0.3 is below 3/10
}

namespace {

// x * y rounded to the double below (down) or above (up), by MPFR: the exact product rounded once.
double mpfr_product(double x, double y, bool up) {
  mpfr_t a, b, r;
  mpfr_inits2(53, a, b, r, static_cast<mpfr_ptr>(nullptr));
  mpfr_set_d(a, x, MPFR_RNDN);
  mpfr_set_d(b, y, MPFR_RNDN);
  mpfr_mul(r, a, b, up ? MPFR_RNDU : MPFR_RNDD);
  const double v = mpfr_get_d(r, up ? MPFR_RNDU : MPFR_RNDD);
  mpfr_clears(a, b, r, static_cast<mpfr_ptr>(nullptr));
  return v;
}

// Finite doubles of every kind: zeros of both signs, subnormals, magnitudes near overflow, and
// random mantissas.
std::vector<double> sample_bounds(std::mt19937_64& rng, int count) {
  std::vector<double> v{0.0, -0.0, 1.0, -1.0, 0.1, -3.0, 5e-324, -5e-324, 1e-310, 1e300, -1e300,
                        std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()};
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-60, 60);
  while (static_cast<int>(v.size()) < count) v.push_back(std::ldexp(mantissa(rng), exponent(rng)));
  return v;
}

}  // namespace

TEST_CASE("products and squares are the exact ranges rounded outward once") {
  std::mt19937_64 rng(20261217);
  const std::vector<double> bounds = sample_bounds(rng, 48);
  UpwardRounding up;
  std::size_t checked = 0;
  for (double a : bounds)
    for (double b : bounds)
      for (int trial = 0; trial < 6; ++trial) {
        const double c = bounds[rng() % bounds.size()], d = bounds[rng() % bounds.size()];
        const Interval x(std::min(a, b), std::max(a, b)), y(std::min(c, d), std::max(c, d));
        const double xs[2] = {x.lower(), x.upper()}, ys[2] = {y.lower(), y.upper()};
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (double p : xs)
          for (double q : ys) {
            lo = std::min(lo, mpfr_product(p, q, false));
            hi = std::max(hi, mpfr_product(p, q, true));
          }
        const Interval z = x * y;
        INFO(x.lower() << " " << x.upper() << " * " << y.lower() << " " << y.upper());
        REQUIRE(z.lower() == lo);
        REQUIRE(z.upper() == hi);
        Interval w = x;
        w *= y;
        REQUIRE((w.lower() == lo && w.upper() == hi));
        const Interval s = sqr(x);
        const double small = contains(x, 0.0) ? 0.0 : std::min(std::abs(x.lower()), std::abs(x.upper()));
        const double big = std::max(std::abs(x.lower()), std::abs(x.upper()));
        REQUIRE(s.lower() == mpfr_product(small, small, false));
        REQUIRE(s.upper() == mpfr_product(big, big, true));
        ++checked;
      }
  REQUIRE(checked == bounds.size() * bounds.size() * 6);
}

TEST_CASE("products and squares with infinite or empty operands") {
  UpwardRounding up;
  const Interval e = empty_interval();
  auto same = [](const Interval& z, double lo, double hi) { return z.lower() == lo && z.upper() == hi; };
  CHECK(same(Interval(0.0, 1.0) * Interval(1.0, kInf), 0.0, kInf));  // 0 * inf kept out
  CHECK(same(Interval(0.0, 0.0) * entire_interval(), 0.0, 0.0));
  CHECK(same(Interval(-1.0, 2.0) * Interval(-kInf, 3.0), -kInf, kInf));
  CHECK(same(Interval(1.0, 2.0) * Interval(3.0, kInf), 3.0, kInf));
  CHECK(same(Interval(-2.0, -1.0) * Interval(3.0, kInf), -kInf, -3.0));
  CHECK(same(Interval(0.0, 1.0) * Interval(-kInf, 1.0), -kInf, 1.0));
  CHECK(same(Interval(1e300, 1e300) * Interval(1e300, 1e300), std::numeric_limits<double>::max(), kInf));
  CHECK(is_empty(e * Interval(1.0, 2.0)));
  CHECK(is_empty(Interval(0.0, 0.0) * e));
  CHECK(is_empty(e * entire_interval()));
  CHECK(same(sqr(Interval(-kInf, -5.0)), 25.0, kInf));
  CHECK(same(sqr(entire_interval()), 0.0, kInf));
  CHECK(same(sqr(Interval(-3.0, 2.0)), 0.0, 9.0));
  CHECK(is_empty(sqr(e)));
}

TEST_CASE("division and domains follow set semantics") {
  UpwardRounding up;
  const Interval q = Interval(1.0, 2.0) / Interval(0.0, 4.0);
  REQUIRE(q.lower() == 0.25);
  REQUIRE(q.upper() == kInf);
  const Interval z = Interval(0.0) / Interval(0.0, 7.0);
  REQUIRE(z.lower() == 0.0);
  REQUIRE(z.upper() == 0.0);
  REQUIRE(is_empty(Interval(1.0, 2.0) / Interval(0.0)));
  const Interval r = sqrt(Interval(-1.0, 4.0));
  REQUIRE(r.lower() == 0.0);
  REQUIRE(r.upper() == 2.0);
  REQUIRE(is_empty(log(Interval(-2.0, -1.0))));
  REQUIRE(is_empty(sqrt(Interval(-2.0, -1.0))));
  REQUIRE(is_empty(exp(log(Interval(-2.0, -1.0)))));
}

TEST_CASE("integer powers") {
  UpwardRounding up;
  const Interval s = pow_int(Interval(-1.0, 2.0), 2);
  REQUIRE(s.lower() == 0.0);
  REQUIRE(s.upper() == 4.0);
  const Interval c = pow_int(Interval(-1.0, 2.0), 3);
  REQUIRE(c.lower() == -1.0);
  REQUIRE(c.upper() == 8.0);
  const Interval z = pow_int(Interval(0.0), 0);
  REQUIRE(z.lower() == 1.0);
  const Interval inv = pow_int(Interval(0.0, 1.0), -2);
  REQUIRE(inv.lower() == 1.0);
  REQUIRE(inv.upper() == kInf);
  REQUIRE(is_empty(pow_int(Interval(0.0), -1)));
}

TEST_CASE("signs: set-valued and three-valued") {
  UpwardRounding up;
  const Interval s = sign(Interval(-1.0, 2.0));
  REQUIRE(s.lower() == -1.0);
  REQUIRE(s.upper() == 1.0);
  REQUIRE(sign(Interval(0.0, 2.0)).lower() == 0.0);
  REQUIRE(definite_sign(Interval(0.5, 2.0)) == 1);
  REQUIRE(definite_sign(Interval(-3.0, -0.5)) == -1);
  REQUIRE(definite_sign(Interval(-3.0, 0.5)) == 0);
  REQUIRE(definite_sign(Interval(0.0, 0.5)) == 0);
}

TEST_CASE("signed and real powers") {
  UpwardRounding up;
  const Interval a = spow(Interval(-8.0, 1.0), Interval(1.0 / 3.0));
  REQUIRE(a.lower() <= -1.9999999);
  REQUIRE(a.upper() >= 1.0);
  REQUIRE(a.lower() >= -2.0000001);
  const Interval p = pow(Interval(0.0, 4.0), Interval(0.5));
  REQUIRE(p.lower() == 0.0);
  REQUIRE(p.upper() == 2.0);
  REQUIRE(is_empty(pow(Interval(0.0), Interval(-1.0, 0.0))));
  REQUIRE(is_empty(pow(Interval(-2.0, -1.0), Interval(2.0))));
}

TEST_CASE("trigonometric extrema are detected") {
  UpwardRounding up;
  const Interval s = sin(Interval(1.0, 2.0));
  REQUIRE(s.upper() == 1.0);
  REQUIRE(s.lower() <= std::sin(1.0));
  const Interval c = cos(Interval(3.0, 3.5));
  REQUIRE(c.lower() == -1.0);
  const Interval t = tan(Interval(1.5, 1.6));
  REQUIRE(t.lower() == -kInf);
  const Interval t2 = tan(Interval(0.0, 1.5));
  REQUIRE(t2.upper() < 20);
}

TEST_CASE("decimal text is enclosed outward") {
  const Interval tenth = enclose_decimal("0.1");
  REQUIRE(tenth.lower() < 0.1000000000000000055511151231257827);
  REQUIRE(tenth.upper() == 0.1);
  const Interval exact = enclose_decimal("0.5");
  REQUIRE(exact.lower() == 0.5);
  REQUIRE(exact.upper() == 0.5);
  const Interval hex = enclose_decimal("0x1.8p+1");
  REQUIRE(hex.lower() == 3.0);
  REQUIRE(hex.upper() == 3.0);
  REQUIRE(enclose_decimal("-inf").lower() == -kInf);
  REQUIRE(enclose_decimal("1e400").lower() == std::numeric_limits<double>::max());
  REQUIRE(enclose_decimal("1e400").upper() == kInf);
  REQUIRE_THROWS_AS(enclose_decimal("0.1x"), std::invalid_argument);
  REQUIRE_THROWS_AS(enclose_decimal(""), std::invalid_argument);
  REQUIRE_THROWS_AS(enclose_decimal("nan"), std::invalid_argument);
  REQUIRE(format_double(0.1) == "0.1");
  REQUIRE(format_double(-kInf) == "-inf");
}

TEST_CASE("Eigen interval matrices") {
  UpwardRounding up;
  IntervalMatrix a(2, 2);
  a << Interval(1.0, 2.0), Interval(0.0), Interval(-1.0), Interval(3.0);
  Eigen::Vector2d x(1.0, 2.0);
  const IntervalVector y = a * x.cast<Interval>();
  REQUIRE(y(0).lower() == 1.0);
  REQUIRE(y(0).upper() == 2.0);
  REQUIRE(y(1).lower() == 5.0);
  const IntervalMatrix at = a.transpose();
  REQUIRE(at(0, 1).lower() == -1.0);
  const IntervalMatrix aa = a * a;
  REQUIRE(aa(0, 0).lower() == 1.0);
  REQUIRE(aa(0, 0).upper() == 4.0);
  const IntervalMatrix scaled = 2.0 * a;
  REQUIRE(scaled(0, 0).upper() == 4.0);
  const Eigen::MatrixXd m = midpoint(a);
  REQUIRE(m(0, 0) == 1.5);
  IntervalVector e(2);
  e << Interval(0.5, 1.0), Interval(-1.0, 2.0);
  const IntervalMatrix sa = signed_abs_matrix(e);
  REQUIRE(sa(1, 0).lower() == -1.0);  // e_1 * sign(e_0) = e_1
  REQUIRE(sa(0, 1).lower() == 0.0);   // sign(e_1) = 0
  IntervalMatrix p = IntervalMatrix::Identity(2, 2);
  const Interval qf = quadratic_form(e, p);
  REQUIRE(qf.lower() == 0.25);
  REQUIRE(qf.upper() == 5.0);
  const auto pinv = pseudo_inverse_column(e);
  REQUIRE(pinv.size() == 2);
}
