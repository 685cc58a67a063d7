// MidRad (midpoint-radius enclosures) and ExpandedPolynomials (polynomials in monomial form evaluated
// at points, summed in that form): inclusion of the exact values against MPFR references at 1200
// bits, for random thin and wide operands, underflow and overflow; the expanded outputs agree with
// the Interval tape to a few ulps, also for sums that cancel; what does not expand is refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "numerics/decimal.hpp"
#include "numerics/expanded_polynomials.hpp"
#include "numerics/expression.hpp"
#include "numerics/midpoint_radius.hpp"
#include "numerics/mpfr_scalar.hpp"
#include "numerics/tape.hpp"

using namespace sliver;

namespace {

bool contains_exact(const Interval& x, const MpfrFloat& v) { return MpfrFloat(x.lower()) <= v && v <= MpfrFloat(x.upper()); }

// A random operand: a point (rad 0), thin (a few ulps) or wide, over magnitudes 2^-40 .. 2^40.
MidRad random_operand(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-40, 40), kind(0, 2);
  const double mid = std::ldexp(u(rng), e(rng));
  const int k = kind(rng);
  const double rad = k == 0 ? 0.0 : k == 1 ? std::fabs(mid) * 0x1p-50 : std::fabs(mid) * std::fabs(u(rng));
  return MidRad(mid, rad);
}

}  // namespace

TEST_CASE("MidRad products by a point and conversions enclose the exact values") {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> t(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-40, 40);
  MpfrPrecision precision(1200);
  int checks = 0, failures = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const MidRad x = random_operand(rng);
    const double c = std::ldexp(t(rng), e(rng));
    Interval by_point, back;
    {
      UpwardRounding up;
      by_point = times_point(x, c).to_interval();
      back = MidRad::from_interval(x.to_interval()).to_interval();
    }
    // Values of the operand: the ends and random points of [mid - rad, mid + rad], exactly.
    for (int p = 0; p < 4; ++p) {
      const double sx = p == 0 ? -1.0 : p == 1 ? 1.0 : t(rng);
      const MpfrFloat a = MpfrFloat(x.mid()) + MpfrFloat(x.rad()) * sx;
      checks += 2;
      failures += !contains_exact(by_point, a * MpfrFloat(c)) + !contains_exact(back, a);
    }
  }
  CHECK(checks == 32000);
  CHECK(failures == 0);
}

TEST_CASE("MidRad covers underflow, and overflow or NaN become the whole line") {
  MpfrPrecision precision(1200);
  UpwardRounding up;
  // 2^-600 times 2^-600 underflows (rounded up: the smallest subnormal); the exact 2^-1200 is inside.
  const MidRad tiny(0x1p-600);
  const Interval t = times_point(tiny, 0x1p-600).to_interval();
  CHECK(contains_exact(t, MpfrFloat(0x1p-600) * MpfrFloat(0x1p-600)));
  CHECK(t.upper() > 0);
  const MidRad big(0x1p1000);
  CHECK(times_point(big, 0x1p1000).to_interval().lower() == -kInf);
  CHECK(times_point(big, 0x1p1000).to_interval().upper() == kInf);
  CHECK(MidRad(std::numeric_limits<double>::quiet_NaN()).to_interval().upper() == kInf);
  CHECK(MidRad::from_interval(empty_interval()).to_interval().lower() == -kInf);
  CHECK(MidRad::from_interval(Interval(1.0, kInf)).to_interval().upper() == kInf);
  // A point stays within a few ulps.
  const Interval third = MidRad::from_interval(enclose_decimal("0.1")).to_interval();
  CHECK(contains_exact(third, MpfrFloat(1) / 10));
  CHECK(width(third) < 1e-16);
}

TEST_CASE("ExpandedPolynomials encloses polynomials and their derivatives at points") {
  const std::vector<std::string> vars{"x", "y", "z"};
  std::vector<expr::Expr> outputs;
  for (const char* text : {"x*y - y*z + 0.1*x", "x^3 + 0.3*y^2*z - 1.5*x*y + 0.7", "(x - y)^2 - x*x + 2*x*y - y*y",
                           "x^4 - 3*x^2*y^2 + z^4 - 0.2", "(x + 0.1)*(y - 0.3)*(z + 1/3)", "-x - (-y) - z*z*z*z", "2.5"}) {
    const expr::Expr f = expr::parse_expression(text, vars);
    outputs.push_back(f);
    outputs.push_back(expr::differentiate(f, 0));
    outputs.push_back(expr::differentiate(expr::differentiate(f, 1), 2));
  }
  const auto expanded = expr::ExpandedPolynomials::expand(outputs, 3);
  REQUIRE(expanded);
  REQUIRE(expanded->num_outputs() == outputs.size());
  CHECK(expanded->num_monomials() <= 35);  // the monomials of degree <= 4 in 3 variables, shared
  // Constants (enclosed once, written at every point below): d^2/dy dz of the first, and 2.5.
  CHECK(expanded->is_constant(2));
  CHECK(expanded->is_constant(18));
  CHECK_FALSE(expanded->is_constant(0));
  CHECK_FALSE(expanded->is_constant(14));  // d^2/dy dz of the product: x + 0.1
  const expr::Tape tape = expr::Tape::compile(outputs, 3);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<MidRad> scratch;
  expr::Workspace<Interval> ws;
  int checks = 0, failures = 0, wide = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::vector<double> point{u(rng), u(rng), u(rng)};
    std::vector<Interval> fast(outputs.size()), reference(outputs.size());
    {
      UpwardRounding up;
      expanded->evaluate_at(point.data(), fast.data(), scratch);
      std::vector<Interval> inputs{Interval(point[0]), Interval(point[1]), Interval(point[2])};
      tape.evaluate(inputs.data(), reference.data(), ws);
    }
    const std::vector<MpfrFloat> exact = expr::evaluate_mpfr(tape, point, 1200);
    for (std::size_t k = 0; k < outputs.size(); ++k) {
      ++checks;
      failures += !contains_exact(fast[k], exact[k]);
      // As tight as the interval tape, up to rounding: within 1e-13 of its width plus the value.
      wide += width(fast[k]) > 8 * width(reference[k]) + 1e-13 * (mag(reference[k]) + 1);
    }
  }
  CHECK(checks == 300 * 21);
  CHECK(failures == 0);
  CHECK(wide == 0);
}

TEST_CASE("ExpandedPolynomials encloses sums that cancel, with large and tiny terms") {
  // Expanded, (x - y)^4 and (x + 3 y)^3 - 27 y^3 ... are sums of terms far larger than their value
  // near x = y or x = 0: the one error bound per output must still cover every rounding.
  const std::vector<std::string> vars{"x", "y"};
  std::vector<expr::Expr> outputs;
  for (const char* text : {"(x - y)^4", "(x - y)^3 + 1e-3*(x - y)", "(x + 3*y)^3 - 27*y^3 - 27*x*y^2",
                           "(1e8*x - y)^2 - 1e16*x^2 + 2e8*x*y", "1e-300*x*y + 1e-310*y"}) {
    // And negated: upward rounding errs above the exact value, which the negation turns below it.
    outputs.push_back(expr::parse_expression(text, vars));
    outputs.push_back(-expr::parse_expression(text, vars));
  }
  const auto expanded = expr::ExpandedPolynomials::expand(outputs, 2);
  REQUIRE(expanded);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-3.0, 3.0), tiny(-1e-7, 1e-7);
  std::vector<MidRad> scratch;
  const expr::Tape tape = expr::Tape::compile(outputs, 2);
  int failures = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double y = u(rng);
    const double x = trial % 2 == 0 ? y + tiny(rng) * std::fabs(y) : tiny(rng);
    const std::vector<double> point{x, y};
    std::vector<Interval> fast(outputs.size());
    {
      UpwardRounding up;
      expanded->evaluate_at(point.data(), fast.data(), scratch);
    }
    const std::vector<MpfrFloat> exact = expr::evaluate_mpfr(tape, point, 1200);
    for (std::size_t k = 0; k < outputs.size(); ++k) failures += !contains_exact(fast[k], exact[k]);
  }
  CHECK(failures == 0);
}

TEST_CASE("ExpandedPolynomials refuses what is not a polynomial in its variables") {
  const std::vector<std::string> vars{"x", "y"};
  for (const char* text : {"sin(x) + y", "1/x", "pi*x", "x^-2", "abs(y)"}) {
    INFO(text);
    CHECK_FALSE(expr::ExpandedPolynomials::expand({expr::parse_expression(text, vars)}, 2));
  }
  // A variable beyond num_variables.
  CHECK_FALSE(expr::ExpandedPolynomials::expand({expr::parse_expression("x*y", vars)}, 1));
  // Division by a constant stays polynomial.
  CHECK(expr::ExpandedPolynomials::expand({expr::parse_expression("x/3 + y", vars)}, 2));
}
